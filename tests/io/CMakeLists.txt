flightid_add_test(io csv_test)
flightid_add_test(io parameter_table_test)
flightid_add_test(io state_space_file_test)

flightid_add_test(core units_test)
flightid_add_test(core names_test)
flightid_add_test(core state_space_test)

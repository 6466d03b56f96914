flightid_add_test(core units_test)
flightid_add_test(core names_test)
flightid_add_test(core state_space_test)
flightid_add_test(core expression_test DEPS Ceres::ceres)
flightid_add_test(core atomic_file_test)
flightid_add_test(core json_writer_test)
flightid_add_test(core sha256_test)
flightid_add_test(core csv_writer_test)
flightid_add_test(core general_format_test)
flightid_add_test(core parallel_for_test)
flightid_add_test(core memory_test)
flightid_add_test(core output_set_test)
flightid_add_test(core output_set_writers_test)
# The kill test starts output_set_writer and kills it 200 times: about 20 s of CPU (62 s on two
# cores shared with a load average of 12; the figures are printed), under the label long; the
# default suite kills it 40 times (20 per scheme of commit).
add_executable(output_set_writer output_set_writer.cc)
target_compile_options(output_set_writer PRIVATE ${FLIGHTID_WARNINGS})
target_link_libraries(output_set_writer PRIVATE flightid_core)
flightid_add_test(core output_set_kill_test)
add_dependencies(test_core_output_set_kill_test output_set_writer)
target_compile_definitions(test_core_output_set_kill_test PRIVATE
  FLIGHTID_OUTPUT_SET_WRITER="$<TARGET_FILE:output_set_writer>")
set_property(TEST core/output_set_kill_test APPEND PROPERTY ENVIRONMENT
  "FLIGHTID_OUTPUT_SET_KILLS=20")
add_test(NAME core/output_set_kill_test_200 COMMAND test_core_output_set_kill_test
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/tmp/output_set_kill_test_200)
set_tests_properties(core/output_set_kill_test_200 PROPERTIES LABELS long
  ENVIRONMENT "FLIGHTID_SOURCE_DIR=${PROJECT_SOURCE_DIR};TEST_TMPDIR=${CMAKE_CURRENT_BINARY_DIR}/tmp/output_set_kill_test_200/;FLIGHTID_OUTPUT_SET_KILLS=100")

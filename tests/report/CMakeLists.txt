flightid_add_test(report mode_report_test)
flightid_add_test(report html_report_test)
flightid_add_test(report svg_plot_test)
# The report opened in headless Chromium (Debian's chromium; the test says so and skips when absent).
add_test(NAME report/html_report_chromium
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/chromium_check.sh $<TARGET_FILE:flightid_cli> ${PROJECT_SOURCE_DIR})
set_tests_properties(report/html_report_chromium PROPERTIES SKIP_RETURN_CODE 77)

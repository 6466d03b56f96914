# Installs flightid into a scratch prefix and builds a tiny outside project against it with
# find_package(flightid) + target_link_libraries(x flightid::flightid).
add_test(NAME consumer/find_package
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run.sh ${PROJECT_BINARY_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/project)
set_tests_properties(consumer/find_package PROPERTIES PASS_REGULAR_EXPRESSION "consumer: short period wn")

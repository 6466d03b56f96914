# Every example of docs/*.md, README.md and the public headers run through `flightid check` (or,
# for fit.json, compared with a real fit's), by tests/docs/check_examples.py (standard library).
find_package(Python3 COMPONENTS Interpreter QUIET)
if(Python3_Interpreter_FOUND)
  add_test(NAME docs/examples
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_examples.py
                   $<TARGET_FILE:flightid_cli> ${PROJECT_SOURCE_DIR})
endif()

add_library(flightid_test_main STATIC test_main.cc)
target_include_directories(flightid_test_main PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(flightid_test_main PRIVATE FLIGHTID_DEFAULT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(flightid_test_main PUBLIC GTest::gtest glog::glog flightid)

foreach(area core io atmosphere frames inputs models simulate trim modes frequency identify validate report pipeline validation apps consumer)
  add_subdirectory(${area})
endforeach()

# The documented examples (docs/, README.md, the headers) checked by flightid check.
add_subdirectory(docs)

# Google Benchmark programs; run them with `bench/run.sh` (results go to bench/RESULTS.md).
add_library(flightid_bench_main STATIC bench_main.cc heap_tracker.cc)
target_link_libraries(flightid_bench_main PUBLIC flightid benchmark::benchmark)
# the C++ model classes of examples/cpp
target_include_directories(flightid_bench_main PUBLIC ${PROJECT_SOURCE_DIR}/examples/cpp)

function(flightid_add_benchmark name)
  add_executable(${name} ${name}.cc)
  target_compile_options(${name} PRIVATE ${FLIGHTID_WARNINGS})
  target_link_libraries(${name} PRIVATE flightid_bench_main)
  target_compile_definitions(${name} PRIVATE FLIGHTID_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endfunction()

flightid_add_benchmark(modes_benchmark)
flightid_add_benchmark(identify_benchmark)
flightid_add_benchmark(io_benchmark)
flightid_add_benchmark(frequency_benchmark)
# the real-time estimator of a model file (flightid fit --recursive)
flightid_add_benchmark(recursive_fit_benchmark)
# the filter-error method (issue #17)
flightid_add_benchmark(filter_error_benchmark)
# flight-path reconstruction (issue #19)
flightid_add_benchmark(reconstruct_benchmark)

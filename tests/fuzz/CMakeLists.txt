# libFuzzer targets, built only with clang (configure a separate folder with
# -DCMAKE_CXX_COMPILER=clang++ -DFLIGHTID_BUILD_FUZZERS=ON; `make fuzz` does it): the libraries
# they use are compiled with the same coverage and sanitizer instrumentation.
foreach(name flight_log expression model_file ulog)
  add_executable(${name}_fuzzer ${name}_fuzzer.cc)
  target_compile_options(${name}_fuzzer PRIVATE -fsanitize=fuzzer)
  target_link_options(${name}_fuzzer PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${name}_fuzzer PRIVATE flightid_models flightid_io flightid_core)
endforeach()

# The subcommands are an OBJECT library so that every command's static registration is linked
# into the executable (and into the app tests, which call RunXxx directly).
add_library(flightid_commands OBJECT command.cc shared_flags.cc batch_command.cc demo_command.cc design_command.cc fit_command.cc init_command.cc linearize_command.cc modes_command.cc montecarlo_command.cc predict_command.cc reconstruct_command.cc report_command.cc simulate_command.cc trim_command.cc validate_command.cc
  # frequency-domain analyses
  frequency_response_command.cc)
target_include_directories(flightid_commands PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(flightid_commands PRIVATE ${FLIGHTID_WARNINGS})
target_link_libraries(flightid_commands PUBLIC flightid gflags glog::glog)

add_executable(flightid_cli flightid.cc)
set_target_properties(flightid_cli PROPERTIES OUTPUT_NAME flightid)
target_compile_options(flightid_cli PRIVATE ${FLIGHTID_WARNINGS})
target_link_libraries(flightid_cli PRIVATE flightid_commands)
flightid_link_dependencies_statically(flightid_cli)
install(TARGETS flightid_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

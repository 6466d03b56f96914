# Layers, bottom to top (a PUBLIC link means "may include"; see README.md in this folder):
#   core -> frames -> io -> atmosphere -> models -> inputs -> simulate, trim -> modes
#   -> frequency -> identify -> validate -> report -> pipeline; apps may use everything.
add_subdirectory(core)
add_subdirectory(frames)
add_subdirectory(io)
add_subdirectory(atmosphere)
add_subdirectory(models)
add_subdirectory(inputs)
add_subdirectory(simulate)
add_subdirectory(trim)
add_subdirectory(modes)
add_subdirectory(frequency)
add_subdirectory(identify)
add_subdirectory(validate)
add_subdirectory(report)
add_subdirectory(pipeline)

# The umbrella target other projects link: flightid::flightid.
add_library(flightid INTERFACE)
set_target_properties(flightid PROPERTIES EXPORT_NAME flightid)
target_link_libraries(flightid INTERFACE
  flightid_core flightid_io flightid_atmosphere flightid_frames flightid_models
  flightid_inputs flightid_simulate flightid_trim flightid_modes flightid_frequency
  flightid_identify flightid_validate flightid_report flightid_pipeline)
install(TARGETS flightid EXPORT flightidTargets)

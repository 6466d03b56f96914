flightid_add_library(simulate
  SOURCES linear_simulation.cc maneuver_file.cc synthetic_log.cc turbulence.cc
  DEPS flightid::models flightid::inputs flightid::io
  INSTALL_INTERNAL)

flightid_add_library(modes
  SOURCES modal_analysis.cc approximations.cc aircraft_modes.cc mode_uncertainty.cc
  DEPS flightid::models flightid::simulate)

flightid_add_library(modes
  SOURCES aircraft_modes.cc approximations.cc fitted_modes.cc modal_analysis.cc mode_uncertainty.cc
  DEPS flightid::core flightid::models Eigen3::Eigen)

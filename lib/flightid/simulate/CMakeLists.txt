flightid_add_library(simulate
  SOURCES linear_simulation.cc maneuver_file.cc synthetic_log.cc turbulence.cc
  DEPS flightid::core flightid::io flightid::models flightid::inputs Eigen3::Eigen Ceres::ceres
  INSTALL_INTERNAL)

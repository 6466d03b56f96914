flightid_add_library(inputs
  SOURCES signals.cc
  DEPS flightid::core Ceres::ceres)

flightid_add_library(inputs
  SOURCES signals.cc
  PRIVATE_DEPS Ceres::ceres)

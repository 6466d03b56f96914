flightid_add_library(validate
  SOURCES validation.cc
  DEPS flightid::core flightid::io flightid::modes Eigen3::Eigen
  PRIVATE_DEPS flightid::models)

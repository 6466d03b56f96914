flightid_add_library(trim
  SOURCES linear_trim.cc model_trim.cc operating_point.cc
  DEPS flightid::models Ceres::ceres
  PRIVATE_DEPS flightid::core Eigen3::Eigen)

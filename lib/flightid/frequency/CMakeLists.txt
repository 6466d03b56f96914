flightid_add_library(frequency
  SOURCES fourier_transform.cc
  DEPS flightid::core Eigen3::Eigen Ceres::ceres)

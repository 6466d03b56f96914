flightid_add_library(frequency
  SOURCES fourier_transform.cc frequency_regression.cc transfer_function.cc frequency_output_error.cc spectral_estimates.cc equivalent_system.cc recursive_fourier.cc
  DEPS flightid::core Eigen3::Eigen Ceres::ceres)

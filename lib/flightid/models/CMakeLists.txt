flightid_add_library(models
  SOURCES aircraft_linearization.cc builtin_functions.cc coefficients.cc compiled_model.cc derivative_table.cc linear_models.cc linearize.cc unit_check.cc
  DEPS flightid::core flightid::io Eigen3::Eigen Ceres::ceres
  PRIVATE_DEPS flightid::atmosphere
  INSTALL_INTERNAL)

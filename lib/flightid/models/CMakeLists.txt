flightid_add_library(models
  SOURCES linear_models.cc coefficients.cc derivative_table.cc compiled_model.cc linearize.cc aircraft_linearization.cc unit_check.cc
  DEPS flightid::core flightid::frames flightid::atmosphere flightid::io Ceres::ceres)

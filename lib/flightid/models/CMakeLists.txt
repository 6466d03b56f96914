flightid_add_library(models
  SOURCES linear_models.cc coefficients.cc derivative_table.cc
  DEPS flightid::core flightid::frames flightid::atmosphere flightid::io)

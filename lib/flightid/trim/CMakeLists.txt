flightid_add_library(trim
  SOURCES linear_trim.cc
  DEPS flightid::models)

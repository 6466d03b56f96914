flightid_add_library(atmosphere
  SOURCES standard_atmosphere.cc
  DEPS flightid::core)

flightid_add_library(atmosphere
  SOURCES standard_atmosphere.cc
  PRIVATE_DEPS flightid::core)

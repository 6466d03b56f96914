flightid_add_library(validate
  SOURCES validation.cc
  DEPS flightid::modes flightid::io)

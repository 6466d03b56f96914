flightid_add_library(simulate
  SOURCES linear_simulation.cc
  DEPS flightid::models)

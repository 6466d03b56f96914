flightid_add_library(core
  SOURCES error.cc names.cc units.cc state_space.cc
  DEPS Eigen3::Eigen)

flightid_add_library(io
  SOURCES csv.cc parameter_table.cc state_space_file.cc
  DEPS flightid::core)

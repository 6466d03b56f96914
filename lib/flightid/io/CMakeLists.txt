flightid_add_library(io
  SOURCES input_file.cc csv.cc parameter_table.cc state_space_file.cc yaml_reader.cc model_file.cc flight_log.cc experiment_file.cc
  DEPS flightid::core yaml-cpp)

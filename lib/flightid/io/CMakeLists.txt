flightid_add_library(io
  SOURCES csv.cc parameter_table.cc state_space_file.cc yaml_reader.cc model_file.cc flight_log.cc experiment_file.cc
          ulog.cc
  DEPS flightid::core flightid::frames yaml-cpp)

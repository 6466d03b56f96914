flightid_add_library(io
  SOURCES csv.cc experiment_file.cc fit_files.cc flight_log.cc input_file.cc model_file.cc parameter_table.cc state_space_file.cc ulog.cc ulog_channels.cc ulog_formats.cc ulog_info.cc ulog_parser.cc yaml_reader.cc
  DEPS flightid::core yaml-cpp
  PRIVATE_DEPS flightid::frames)

flightid_add_library(report
  SOURCES json_writer.cc mode_report.cc
  DEPS flightid::modes)

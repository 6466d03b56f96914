flightid_add_library(report
  SOURCES json_writer.cc mode_report.cc fit_report.cc
  DEPS flightid::modes flightid::identify)

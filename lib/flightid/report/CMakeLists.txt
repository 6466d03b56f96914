flightid_add_library(report
  SOURCES html_report.cc linear_report.cc mode_report.cc svg_plot.cc
  DEPS flightid::modes flightid::identify flightid::validate)

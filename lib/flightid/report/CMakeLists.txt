flightid_add_library(report
  SOURCES mode_report.cc fit_report.cc svg_plot.cc html_report.cc
  DEPS flightid::modes flightid::identify flightid::validate)

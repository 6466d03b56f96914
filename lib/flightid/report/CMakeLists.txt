flightid_add_library(report
  SOURCES html_report.cc html_report_results.cc linear_report.cc mode_report.cc svg_plot.cc
  DEPS flightid::core flightid::models flightid::modes flightid::validate
  PRIVATE_DEPS flightid::identify)

flightid_add_library(identify
  SOURCES experiment.cc output_error.cc cost_functions/segment_cost.cc
  DEPS flightid::models flightid::simulate flightid::io Ceres::ceres)

flightid_add_library(identify
  SOURCES experiment.cc output_error.cc synthetic_experiment.cc cost_functions/segment_cost.cc
  DEPS flightid::models flightid::inputs flightid::simulate flightid::io Ceres::ceres)

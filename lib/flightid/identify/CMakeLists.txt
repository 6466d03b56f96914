flightid_add_library(identify
  SOURCES equation_error.cc stepwise_regression.cc experiment.cc fit_metrics.cc information.cc multiple_shooting.cc noise_gauss_newton.cc noise_relaxation.cc output_error.cc output_error_problem.cc output_error_summary.cc output_error_uncertainty.cc parameter_layout.cc monte_carlo.cc prediction.cc robust_loss.cc synthetic_experiment.cc cost_functions/segment_cost.cc cost_functions/compressed_segment_cost.cc
  DEPS flightid::models flightid::inputs flightid::simulate flightid::io Ceres::ceres)

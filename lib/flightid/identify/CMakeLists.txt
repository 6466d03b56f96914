flightid_add_library(identify
  SOURCES equation_error.cc cross_check.cc stabilized_output_error.cc stepwise_regression.cc experiment.cc experiment_description.cc experiment_record.cc fit_metrics.cc information.cc multiple_shooting.cc noise_gauss_newton.cc noise_relaxation.cc output_error.cc output_error_problem.cc output_error_summary.cc output_error_uncertainty.cc parameter_layout.cc monte_carlo.cc prediction.cc robust_loss.cc synthetic_experiment.cc cost_functions/segment_cost.cc cost_functions/compressed_segment_cost.cc cost_functions/sample_rows.cc relaxation_options.cc
  # frequency-domain identification
  frequency_estimators.cc frequency_domain_equation_error.cc frequency_domain_output_error.cc
  recursive_frequency_estimator.cc internal/frequency_core.cc internal/frequency_fit_common.cc
  internal/state_regressors.cc internal/real_fft.cc
  # the filter-error method
  filter_error.cc filter_error_summary.cc cost_functions/filter_cost.cc
  DEPS flightid::core flightid::io flightid::models flightid::simulate flightid::frequency
       Eigen3::Eigen Ceres::ceres
  PRIVATE_DEPS flightid::inputs flightid::trim)

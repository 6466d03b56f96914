add_library(flightid_test_synthetic STATIC synthetic.cc)
target_link_libraries(flightid_test_synthetic PUBLIC flightid_test_main)
target_include_directories(flightid_test_synthetic PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

flightid_add_test(identify experiment_test)
flightid_add_test(identify output_error_test DEPS flightid_test_synthetic)
flightid_add_test(identify segment_cost_test DEPS flightid_test_synthetic)
# Label `long`: a hundred fits (monte_carlo_test) and a 12-state fit with 22 Jet parameters
# (turbulence_fit_test) take 1-2 s here but about 107 s each under the sanitizers, most of the
# Sanitize half of `make test`. That half skips the label (Makefile SANITIZE_CTEST_ARGS); their
# code paths run sanitized in cli_montecarlo, cli_montecarlo_plan and nonlinear_model_test.
# turbulence_fit_test also has the filter-error fit of the same flight with 20 states (8 of
# them Dryden gust states) and 4 process-noise terms: about 17 s of CPU in Release.
# The filter-error Monte Carlo in turbulence (100 filter-error fits, about 45 s) is its own
# entry, so that ctest -j runs it beside the others.
flightid_add_test(identify monte_carlo_test DEPS flightid_test_synthetic LABELS long
                  LONG_CASES MonteCarlo.FilterErrorInTurbulenceHasTheRightSigmas)
flightid_add_test(identify attas_test)
flightid_add_test(identify prediction_test)
flightid_add_test(identify fit_metrics_test)
flightid_add_test(identify equation_error_test DEPS flightid_test_synthetic)
flightid_add_test(identify information_test)
flightid_add_test(identify native_model_test DEPS flightid_test_synthetic)
flightid_add_test(identify nonlinear_model_test DEPS flightid_test_synthetic)
flightid_add_test(identify lateral_test DEPS flightid_test_synthetic)
flightid_add_test(identify stepwise_regression_test)
flightid_add_test(identify turbulence_fit_test LABELS long)
flightid_add_test(identify closed_loop_test DEPS flightid_identify)
flightid_add_test(identify noise_gauss_newton_test DEPS flightid_test_synthetic)
# Frequency-domain identification.
flightid_add_test(identify frequency_estimators_test)
flightid_add_test(identify recursive_frequency_estimator_test DEPS flightid_test_synthetic)
# Time shifts as unknowns: the interpolation and a planted 60 ms elevator delay (issue 19).
flightid_add_test(identify channel_shift_test)
# The filter-error method.
flightid_add_test(identify filter_cost_test DEPS flightid_test_synthetic)
flightid_add_test(identify filter_error_test DEPS flightid_pipeline)
flightid_add_test(identify column_threads_test DEPS flightid_test_synthetic)

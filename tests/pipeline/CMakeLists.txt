flightid_add_test(pipeline init_pipeline_test)
# Flight-path reconstruction on the simulated nose-boom flight and on ATTAS (issue 19).
flightid_add_test(pipeline reconstruct_pipeline_test)
# The data's frequency responses against the true and the fitted model's transfer functions, on
# nearly independent frequencies, against a binomial bound (issue 18).
flightid_add_test(pipeline frequency_response_pipeline_test)

flightid_add_test(pipeline init_pipeline_test)
# Flight-path reconstruction on the simulated nose-boom flight and on ATTAS (issue 19).
flightid_add_test(pipeline reconstruct_pipeline_test)

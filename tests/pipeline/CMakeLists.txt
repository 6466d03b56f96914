flightid_add_test(pipeline init_pipeline_test)
# Flight-path reconstruction on the simulated nose-boom flight and on ATTAS (issue 19). The wind
# flight's reconstruction (1 s in Release, about 40 s under the sanitizers) is labelled `long`.
flightid_add_test(pipeline reconstruct_pipeline_test
                  LONG_CASES Reconstruction.ConstantWindIsRecoveredWithinThreeSigma)
# The data's frequency responses against the true and the fitted model's transfer functions, on
# nearly independent frequencies, against a binomial bound (issue 18).
flightid_add_test(pipeline frequency_response_pipeline_test)

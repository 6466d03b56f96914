flightid_add_test(pipeline init_pipeline_test)
# Flight-path reconstruction on the simulated nose-boom flight and on ATTAS (issue 19). The wind
# flight's reconstruction and the two output-delay flights (1-4 s each in Release, 40-90 s each
# under the sanitizers) are labelled `long`; the output-shift rows they exercise run sanitized in
# identify/segment_cost_test (SegmentCost.OutputShiftJacobianAgreesWithFiniteDifferences).
flightid_add_test(pipeline reconstruct_pipeline_test
                  LONG_CASES Reconstruction.ConstantWindIsRecoveredWithinThreeSigma:Reconstruction.*OutputDelaysAreRecovered)
# The data's frequency responses against the true and the fitted model's transfer functions, on
# nearly independent frequencies, against a binomial bound (issue 18).
flightid_add_test(pipeline frequency_response_pipeline_test)
# fit and batch on a reconstruction experiment write its corrected log (issue 19).
flightid_add_test(pipeline fit_or_reconstruct_test)

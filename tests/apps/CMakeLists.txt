flightid_add_test(apps modes_command_test DEPS flightid_commands)

# The executable itself: `help <command>` lists only that command's flags; bad usage exits 2.
add_test(NAME apps/cli_help_modes COMMAND $<TARGET_FILE:flightid_cli> help modes)
set_tests_properties(apps/cli_help_modes PROPERTIES
  PASS_REGULAR_EXPRESSION "--model" FAIL_REGULAR_EXPRESSION "logtostderr|flagfile")
add_test(NAME apps/cli_unknown_command COMMAND $<TARGET_FILE:flightid_cli> frobnicate)
set_tests_properties(apps/cli_unknown_command PROPERTIES WILL_FAIL TRUE)
add_test(NAME apps/cli_demo_model COMMAND $<TARGET_FILE:flightid_cli> modes
         --model=datasets/aircraft/nt33a/derivatives.csv WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(apps/cli_demo_model PROPERTIES PASS_REGULAR_EXPRESSION "short period wn \\(rad/s\\)")
flightid_add_test(apps fit_command_test DEPS flightid_commands)
flightid_add_test(apps init_command_test DEPS flightid_commands)
# frequency-response and fit --recursive
flightid_add_test(apps frequency_response_command_test DEPS flightid_commands)
# The main job end to end, as `make demo` runs it.
add_test(NAME apps/demo_main_job COMMAND $<TARGET_FILE:flightid_cli> demo --datasets=datasets
         --demo_out=${CMAKE_BINARY_DIR}/test-demo WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(apps/demo_main_job PROPERTIES PASS_REGULAR_EXPRESSION "12 of 12 derivatives pass")
# The hostile-input corpus (tests/data/bad): every file refused cleanly.
add_test(NAME apps/bad_inputs COMMAND bash ${PROJECT_SOURCE_DIR}/tests/data/bad/run.sh $<TARGET_FILE:flightid_cli>
         ${PROJECT_SOURCE_DIR}/tests/data/bad)
# A misspelled flag is a usage error: exit 2 and the closest flag of the command.
add_test(NAME apps/cli_unknown_flag COMMAND bash -c "\"$0\" modes --model=x --jsno 2> err_unknown_flag.txt; code=$?; grep -q \"did you mean 'json'\" err_unknown_flag.txt && [ $code -eq 2 ]" $<TARGET_FILE:flightid_cli>
         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
# A flag of another command is a usage error naming that command, whether given on the command
# line or read from a --flagfile (apps/flightid.cc lists every flag only in the second case).
add_test(NAME apps/cli_foreign_flag COMMAND bash -c "\"$0\" modes --model=x --threads=2 2> err_foreign_flag.txt; code=$?; grep -q \"is a flag of 'flightid montecarlo'\" err_foreign_flag.txt && [ $code -eq 2 ] && echo --threads=2 > foreign.flags && { \"$0\" modes --model=x --flagfile=foreign.flags 2> err_foreign_flagfile.txt; code=$?; } && grep -q \"is a flag of 'flightid montecarlo'\" err_foreign_flagfile.txt && [ $code -eq 2 ]" $<TARGET_FILE:flightid_cli>
         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
# `flightid trim` of the point-mass model file at its design point (alpha 0.05 rad, de -0.02 rad,
# FE 8000 N: datasets/models/longitudinal_point_mass.yaml), and a bad --given refused with exit 2.
add_test(NAME apps/cli_trim COMMAND $<TARGET_FILE:flightid_cli> trim
         datasets/models/longitudinal_point_mass.yaml --given=V=104.67,theta=0.05,FE=1000
         --free=alpha,de,FE --zero=V_dot,alpha_dot,q_dot --linearize
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(apps/cli_trim PROPERTIES PASS_REGULAR_EXPRESSION
  "input    FE +7999\\.99[0-9]* +N +\\(solved\\).*phugoid")
add_test(NAME apps/cli_trim_bad_value COMMAND bash -c "\"$0\" trim x.yaml --given=V=fast --free=V --zero=V_dot 2> err_trim_bad_value.txt; code=$?; grep -q \"is not name=value\" err_trim_bad_value.txt && [ $code -eq 2 ]" $<TARGET_FILE:flightid_cli>
         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
add_test(NAME apps/cli_montecarlo COMMAND $<TARGET_FILE:flightid_cli> montecarlo
         datasets/experiments/nt33a-longitudinal/experiment.yaml --runs=20
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(apps/cli_montecarlo PROPERTIES PASS_REGULAR_EXPRESSION
  "20 of 20 refits converged.*Mde .*95 % intervals cover the truth")
# The planned maneuver: the bundled 3-2-1-1 flown 20 times and fitted, on 2 threads.
add_test(NAME apps/cli_montecarlo_plan COMMAND $<TARGET_FILE:flightid_cli> montecarlo
         datasets/experiments/nt33a-longitudinal/experiment.yaml --runs=20 --threads=2
         --plan=datasets/flights/nt33a-longitudinal-3211/maneuver.yaml
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(apps/cli_montecarlo_plan PROPERTIES PASS_REGULAR_EXPRESSION
  "20 of 20 refits converged \\(truth: datasets/flights/nt33a-longitudinal-3211/maneuver.yaml.*Mde ")
# `flightid batch`: two bundled experiments on two threads (the summary CSV holds both fits'
# estimates), then the same manifest again: both rows are skipped (resumption); then a bad
# --shard is refused with exit 2.
add_test(NAME apps/cli_batch COMMAND bash -c "rm -rf batch && mkdir batch && printf 'experiment,out\\n%s,lon\\n%s,lat\\n' \"$1/datasets/experiments/nt33a-longitudinal/experiment.yaml\" \"$1/datasets/experiments/nt33a-lateral/experiment.yaml\" > batch/m.csv && \"$0\" batch batch/m.csv --jobs=2 | grep -q '2 rows (shard 0/1), 0 failed' && test -f batch/lat/fit.json && grep -q ',yes,Mde,parameter,' batch/m.summary.csv && grep -q ',yes,Ndr_prime,parameter,' batch/m.summary.csv && \"$0\" batch batch/m.csv | grep -c 'skipped' | grep -q 2 && { \"$0\" batch batch/m.csv --shard=3/2; test $? -eq 2; }" $<TARGET_FILE:flightid_cli> ${PROJECT_SOURCE_DIR}
         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
# The Python peer comparison of issue #7 (bench/peer): the textbook scipy and the careful numpy
# output-error fits land on flightid's estimates to 4 significant digits. Skips (exit 77) where
# Debian's python3-numpy / python3-scipy are not installed; the timings are bench/run.sh's.
if(EXISTS /usr/bin/python3)
  add_test(NAME apps/peer_agreement COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/bench/peer/compare.py
           $<TARGET_FILE:flightid_cli> --check-only)
  set_tests_properties(apps/peer_agreement PROPERTIES SKIP_RETURN_CODE 77
    PASS_REGULAR_EXPRESSION "the same to 4 significant digits")
endif()
# `flightid design`: three orthogonal multisines on interleaved harmonics, peak 2 deg, phases of
# minimized peak factor (below Schroeder's for each); the CSV has the header and 1001 rows.
add_test(NAME apps/cli_design COMMAND bash -c "\"$0\" design --inputs=de,da,dr --band=0.1,2 --period=20 --limit=2 --unit=deg --signals=design.csv > design.txt && grep -q '^time_s,de_deg,da_deg,dr_deg$' design.csv && test $(wc -l < design.csv) -eq 1002 && grep -Ec 'multisine band .*peak (1\\.99[0-9]*|2) deg, relative peak factor 1\\.[01][0-9]* \\(Schroeder 1\\.[23]' design.txt | grep -q 3" $<TARGET_FILE:flightid_cli>
         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
# `flightid trim` writes the operating point of the 6-DOF model, `flightid linearize` reads it:
# stability-axis blocks that decouple (wings level), the Dutch roll among their modes, and a
# state-space file that `flightid modes` reads back.
add_test(NAME apps/cli_trim_linearize COMMAND bash -c "\"$0\" trim \"$1/datasets/models/six_dof.yaml\" --given=u=100,theta=0.05,FE=1000 --free=u,w,de,FE --zero=u_dot,w_dot,q_dot --hold=V=104.67 --operating_point=op.csv > /dev/null && \"$0\" linearize \"$1/datasets/models/six_dof.yaml\" --at=op.csv --state_space=ss.csv > lin.txt && grep -q 'Dutch roll' lin.txt && grep -q 'short period' lin.txt && grep -q '^  Lp. .* 1/s$' lin.txt && grep -q 'they are the whole linear model' lin.txt && \"$0\" modes --model=ss.csv | grep -q '0.1525 .* 1.711j' && { \"$0\" linearize \"$1/datasets/models/six_dof.yaml\" --at=thteta=0.1 2> err_trim_linearize.txt; test $? -eq 2 && grep -q \"did you mean 'theta'\" err_trim_linearize.txt; }" $<TARGET_FILE:flightid_cli> ${PROJECT_SOURCE_DIR}
         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
# `flightid simulate --aircraft`: the bundled 3-2-1-1 maneuver flown by the model file it names,
# given explicitly, gives the bundled log byte for byte and says so in the truth file.
add_test(NAME apps/cli_simulate_aircraft COMMAND bash -c "cd \"$1\" && \"$0\" simulate --maneuver=datasets/flights/nt33a-longitudinal-3211/maneuver.yaml --aircraft=datasets/models/nt33a_longitudinal_body.yaml --seed=2026 --log=\"$2/aircraft.csv\" > /dev/null && cmp \"$2/aircraft.csv\" datasets/flights/nt33a-longitudinal-3211/log.csv && grep -q -- '--aircraft=datasets/models/nt33a_longitudinal_body.yaml --seed=2026' \"$2/aircraft.truth.csv\"" $<TARGET_FILE:flightid_cli> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR})
# `fit` with method stepwise_regression: a simulated short-period flight (tests/data/stepwise), the
# regression's steps and the chosen terms per equation, then the equation-error estimates.
add_test(NAME apps/cli_fit_stepwise COMMAND bash -c "rm -rf stepwise && mkdir stepwise && \"$0\" simulate --maneuver=\"$1/tests/data/stepwise/maneuver.yaml\" --log=stepwise/log.csv > /dev/null && sed \"s|../../../datasets|$1/datasets|\" \"$1/tests/data/stepwise/experiment.yaml\" > stepwise/experiment.yaml && \"$0\" fit stepwise/experiment.yaml --out=stepwise/out > stepwise/fit.txt && grep -q 'stepwise regression (partial F' stepwise/fit.txt && grep -q 'q_dot: R^2 = .*kept: .*Mde' stepwise/fit.txt && grep -q 'stepwise regression, then equation error' stepwise/fit.txt && test -f stepwise/out/estimates.csv" $<TARGET_FILE:flightid_cli> ${PROJECT_SOURCE_DIR}
         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
# The checks of `flightid fit` on the closed-loop trap (identify/cross_check.h).
flightid_add_test(apps fit_checks_test DEPS flightid_commands)
# Filter error as the last remedy of the automatic choice for an unstable aircraft.
flightid_add_test(apps fit_unstable_filter_error_test DEPS flightid_commands)
# Issue 19. `flightid check log.ulg`: the shared PX4 sample logs' info (sample.ulg and the
# appended sample_appended_multiple.ulg, the two with a reference ulog_info output), topics with multi ids,
# message sizes and data points, byte for byte pyulog's ulog_info output (sample_info.txt)
# between the "ulog:" and "ok:" lines; skipped (77) when ../shared is absent.
add_test(NAME apps/cli_check_ulog COMMAND bash -c "f=\"$1/../shared/real-logs/px4-ulog\"; test -f \"$f/sample.ulg\" || exit 77; for n in sample sample_appended_multiple; do \"$0\" check \"$f/$n.ulg\" > check_ulog.txt && sed '1d;$d' check_ulog.txt | cmp - \"$f/$n\"_info.txt && tail -1 check_ulog.txt | grep -q '^ok: the log reads' || exit 1; done" $<TARGET_FILE:flightid_cli> ${PROJECT_SOURCE_DIR}
         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(apps/cli_check_ulog PROPERTIES SKIP_RETURN_CODE 77)
# `flightid reconstruct` of the simulated nose-boom flight: the corrected log with the recorded
# columns and rows (1501 samples), the note with the alpha vane's delay, the fit's files.
add_test(NAME apps/cli_reconstruct COMMAND bash -c "rm -rf fpr && \"$0\" reconstruct \"$1/datasets/experiments/fpr-six-dof/experiment.yaml\" --out=fpr > fpr.txt && head -1 fpr/log.csv | grep -q '^time_s,elevator_deg,ax_mps2,' && test $(wc -l < fpr/log.csv) -eq 1502 && grep -q 'shift_alpha = -0.0[45]' fpr/reconstruction.txt && test -f fpr/fit.json && grep -q 'flight-path reconstruction (output error): converged' fpr.txt" $<TARGET_FILE:flightid_cli> ${PROJECT_SOURCE_DIR}
         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
# A flag value its type cannot hold is a usage error: exit 2 and the flag named (gflags alone
# would exit 1).
add_test(NAME apps/cli_bad_flag_value COMMAND bash -c "\"$0\" montecarlo x.yaml --runs=abc 2> bad_value.txt; code=$?; grep -q -- '--runs=abc is not a valid int32' bad_value.txt && [ $code -eq 2 ] && { \"$0\" montecarlo x.yaml --seed=-1 2> bad_value.txt; test $? -eq 2 && grep -q -- '--seed=-1 is not a valid uint64' bad_value.txt; }" $<TARGET_FILE:flightid_cli>
         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
# validate, report and predict on a fit's folder, moved and from another working directory.
flightid_add_test(apps validate_report_command_test DEPS flightid_commands)
# trim, linearize and simulate in C++: the written files checked against the model itself.
flightid_add_test(apps model_commands_test DEPS flightid_commands)
# design and batch in C++.
flightid_add_test(apps design_batch_command_test DEPS flightid_commands)
# Issue 21: `flightid fit --out=DIR` killed with SIGINT or SIGKILL at seeded moments (four folders
# at once); each kill leaves DIR with the old or the new complete set. 40 kills in the default suite
# (about 3 s of CPU), the 200 of the issue under the label long.
flightid_add_test(apps fit_kill_test)
set_property(TEST apps/fit_kill_test APPEND PROPERTY ENVIRONMENT "FLIGHTID_FIT_KILLS=40")
add_test(NAME apps/fit_kill_test_200 COMMAND test_apps_fit_kill_test WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/tmp/fit_kill_test_200)
set_tests_properties(apps/fit_kill_test_200 PROPERTIES LABELS long
  ENVIRONMENT "FLIGHTID_SOURCE_DIR=${PROJECT_SOURCE_DIR};TEST_TMPDIR=${CMAKE_CURRENT_BINARY_DIR}/tmp/fit_kill_test_200/;FLIGHTID_FIT_KILLS=200")
add_dependencies(test_apps_fit_kill_test flightid_cli)
target_compile_definitions(test_apps_fit_kill_test PRIVATE FLIGHTID_CLI="$<TARGET_FILE:flightid_cli>")
target_link_libraries(test_apps_fit_kill_test PRIVATE flightid_core)
# Issue 21: every command that writes refuses an output that is one of its inputs, and one that
# fails with its output set open leaves the old set as it was (tests/apps/output_is_input.sh).
add_test(NAME apps/output_is_input COMMAND bash ${PROJECT_SOURCE_DIR}/tests/apps/output_is_input.sh
         $<TARGET_FILE:flightid_cli> ${PROJECT_SOURCE_DIR})
# Issue 21: 46 free parameters through multiple shooting (tests/data/many_parameters) end in exit 0
# or 1 (here 1: five iterations do not converge), with the fit's folder written and readable, not
# in SIGFPE or SIGABRT.
add_test(NAME apps/cli_fit_many_parameters COMMAND bash -c "rm -rf many_parameters && \"$0\" fit \"$1/tests/data/many_parameters/experiment.yaml\" --out=many_parameters > many_parameters.txt; code=$?; [ $code -le 1 ] && grep -q 'multiple shooting: 4 pieces' many_parameters.txt && \"$0\" report many_parameters > /dev/null" $<TARGET_FILE:flightid_cli> ${PROJECT_SOURCE_DIR}
         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})

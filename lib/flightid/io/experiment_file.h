// Experiment files: what to fit, to what data, how. YAML, paths relative to the
// file:
//
// clang-format off
// Example (datasets/experiments/nt33a-longitudinal/experiment.yaml):
//
//   model: ../../models/nt33a_longitudinal_body.yaml
//   time: time_s                       # the time column of every data file
//   data:
//     - {name: first, file: ../../flights/nt33a-longitudinal-3211/log.csv,
//        window: [0, 30], initial_state: {u: 0, w: 0, q: 0, theta: 0}}
//     - {name: second, file: ../../flights/nt33a-longitudinal-3211/log.csv,
//        window: [30, 60]}
//   channels:                          # model name -> data column
//     u: u_mps
//     de: {column: elevator_deg, unit: deg, shift: 0}
//     alpha: {expression: "alpha_deg", unit: deg}
//     q: {column: q_dps, unit: deg/s}
//     theta: {column: theta_deg, unit: deg}
//     az: az_mps2
//   fit:
//     method: output_error      # or equation_error, stepwise_regression,
//                               # filter_error, stabilized_output_error,
//                               # frequency_equation_error,
//                               # frequency_output_error
//     f_in: 4                   # stepwise: partial F to enter ...
//     f_out: 4                  # ... and to stay
//     start_values: model       # or equation_error (output error starts
//                               # from its estimates)
//     outputs: [u, alpha, q, theta, az]
//     initial_state: estimate   # or first_sample; values given in a data
//                               # item take precedence
//     noise: estimate           # or {alpha: 1e-6, q: 4e-6} (variances, SI)
//     biases: []                # outputs with a bias per segment
//     interpolation: linear     # inputs between samples: linear | zoh
//     max_iterations: 100
//     convergence: 1e-6         # relative change of det(R) between
//                               # relaxations
//     resample_hz: 0            # resample to a uniform rate (linear), only
//                               # on request
//     robust_loss: none         # huber | cauchy (outlying samples)
//     robust_scale: 1.345       # in noise sigmas (default per loss)
//     multiple_shooting: auto   # or always | never (unstable aircraft)
//     shooting_interval: 1      # s, the length of a piece
//     cross_check: true         # output error checked by equation error
//     band: [0.1, 1.5]          # frequency-domain analysis band, Hz (needed
//                               # by the frequency-domain methods)
//     frequency_spacing: 0      # Hz; 0: each maneuver's resolution 1/T
//     # method filter_error (flightid/identify/filter_error.h):
//     #   process_noise: [w, q]       # states with process noise (F
//     #                               # estimated), or {w: 0.5, q: 0.02}:
//     #                               # start values, (state unit)/sqrt(s);
//     #                               # none: every state the outputs use
//     #   process_noise_fixed: false  # true: F held at the given values
// clang-format on
//
// A channel's unit converts the column to SI; shift moves its samples later by
// that many seconds (linear interpolation); an expression derives a channel
// from columns.
//
// Issue 19 (flightid/identify/experiment.h has the rules):
//   data:
//     - {name: flight, files: [part1.csv, part2.csv]}   # concatenated
//     - {name: px4, file: flight.ulg, resample_hz: 100,  # a PX4 ULog
//        topics: {vehicle_attitude: [phi, rollspeed],
//                 "sensor_combined@1": all}}
//   channels:
//     de: {column: elevator_deg, unit: deg, shift: estimate}  # an unknown
//     alpha: {column: aoa, shift: {start: 0, bounds: [-0.3, 0.3]}}
//   parameters:                  # the model's values for this experiment
//     x_alpha: 6.5
//     q_bias: {value: 0, free: false, bounds: [-0.1, 0.1]}
//   fit:
//     method: flight_path_reconstruction   # flightid/pipeline/
//                                          # reconstruct_pipeline.h
#pragma once

#include <string>

#include "flightid/core/experiment_spec.h"
#include "flightid/io/input_file.h"

namespace flightid::io {

// Reads and checks an experiment file: unknown keys (with the closest known
// one), values out of range and unknown option names are InputErrors naming
// the file, line and column. The `fit:` options come out typed
// (flightid/core/fit_options.h) and valid (FitOptions::IsValid). The file
// must be a regular file within limits.max_yaml_bytes (io/input_file.h); the
// model and data files it names are read later, by their own readers.
ExperimentSpec ReadExperimentFile(
    const std::string& path,
    const ReadLimits& limits = ReadLimits::FromEnvironment());

// `relative` resolved against the folder of `base_file` (absolute paths
// unchanged).
std::string ResolvePath(const std::string& base_file,
                        const std::string& relative);

}  // namespace flightid::io

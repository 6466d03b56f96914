// Experiment files: what to fit, to what data, how. YAML, paths relative to the
// file:
//
//   model: ../../models/short_period_bias.yaml
//   time: time_s                       # the time column of every data file
//   data:
//     - {name: elv1, file: attas_elv1.csv}
//     - {name: elv2, file: attas_elv2.csv, window: [25.04, 50.0],
//        initial_state: {alpha: 0.0389, q: -0.0027}}
//   channels:                          # model name -> data column
//     alpha: alpha_rad
//     de: {column: elevator_deg, unit: deg, shift: -0.02}
//     da: {expression: "(ail_right - ail_left)/2", unit: deg}
//   fit:
//     method: output_error      # or equation_error, stepwise_regression
//     f_in: 4                   # stepwise: partial F to enter ...
//     f_out: 4                  # ... and to stay
//     start_values: model       # or equation_error (output error starts
//                               # from its estimates)
//     outputs: [alpha, q]
//     initial_state: first_sample   # first_sample | estimate | given per
//                                   # data item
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
//
// A channel's unit converts the column to SI; shift moves its samples later by
// that many seconds (linear interpolation); an expression derives a channel
// from columns.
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

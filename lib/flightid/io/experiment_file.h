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

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "flightid/core/expression.h"
#include "flightid/io/input_file.h"

namespace flightid::io {

struct ChannelSpec {
  std::string model_name;
  std::string column;  // or empty when `expression` is given
  std::string expression;
  SourceLocation expression_where;
  std::string unit_text = "";  // empty: the column is already SI
  double to_si = 1.0;
  double shift = 0.0;  // s
  int line = 0;
};

struct DataSpec {
  std::string name;
  std::string file;                                // resolved path
  std::optional<double> window_begin, window_end;  // s
  std::map<std::string, double> initial_state;     // SI, given values
  int line = 0;
};

struct FitSpec {
  std::string method = "output_error";
  std::string start_values = "model";  // model | equation_error
  std::vector<std::string> outputs;
  std::string initial_state = "first_sample";
  bool estimate_noise = true;
  std::map<std::string, double> noise_variance;  // SI^2
  std::vector<std::string> biases;
  std::string interpolation = "linear";
  int max_iterations = 100;
  double convergence = 1e-6;
  double resample_hz = 0.0;
  std::string robust_loss = "none";  // none | huber | cauchy
  double robust_scale = 0.0;         // in noise standard deviations; 0: default
  // Stepwise regression (method: stepwise_regression): partial F to enter
  // and to stay.
  double f_in = 4.0, f_out = 4.0;
  int line = 0;
};

struct ExperimentSpec {
  std::string path;
  std::string model_file;  // resolved path
  std::string time_column = "time";
  std::vector<DataSpec> data;
  std::vector<ChannelSpec> channels;
  FitSpec fit;
};

// The file must be a regular file within limits.max_yaml_bytes
// (io/input_file.h); the model and data files it names are read later, by
// their own readers.
ExperimentSpec ReadExperimentFile(
    const std::string& path,
    const ReadLimits& limits = ReadLimits::FromEnvironment());

// `relative` resolved against the folder of `base_file` (absolute paths
// unchanged).
std::string ResolvePath(const std::string& base_file,
                        const std::string& relative);

}  // namespace flightid::io

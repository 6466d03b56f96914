// Maneuver files: what `flightid simulate` flies and records. YAML, paths
// relative to the file:
//
//   model: ../models/nt33a_longitudinal_body.yaml
//   truth: ../aircraft/nt33a/derivatives.csv   # parameter values by name (else
//   the model's) duration: 30                                # s sample_rate:
//   50                             # Hz initial_state: {u: 0, w: 0} # SI,
//   others 0 inputs:
//     de: {signal: 3211, start: 2, time_unit: 0.9, amplitude: 1.5, unit: deg}
//   channels:                                   # recorded: model inputs and
//   outputs
//     alpha: {column: alpha_deg, unit: deg, noise: 0.1, bias: 0.05}
//     de: {column: elevator_deg, unit: deg, noise: 0.02}
//
// An optional envelope bounds model outputs (SI); a simulation that leaves it
// is an error naming the output, the time and the bound:
//   envelope: {alpha: [-0.35, 0.6], V: [40, 250]}
//
// noise (standard deviation) and bias are in the channel's unit. Further
// sensor errors, each off by default:
//     q: {column: q_dps, unit: deg/s, scale: 0.01, delay: 0.02,
//         resolution: 0.05, dropout: 0.001}
// scale: scale-factor error (recorded = (1 + scale) x true); delay: the
// channel lags the truth by this many seconds (linear interpolation; the
// first samples hold the initial value); resolution: quantization step in the
// channel's unit; dropout: probability of an empty cell per sample (the log
// importer then reports those rows, as it would for a real recorder). The
// recorded value is quantize((1 + scale) x(t - delay) + bias + noise).
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "flightid/inputs/signals.h"

namespace flightid {

struct SensorSpec {
  std::string model_name;
  std::string column;
  std::string unit_text;  // of the recorded column
  double to_si = 1.0;
  double noise = 0.0;       // column unit
  double bias = 0.0;        // column unit
  double scale = 0.0;       // fraction
  double delay = 0.0;       // s
  double resolution = 0.0;  // column unit; 0: none
  double dropout = 0.0;     // probability per sample
};

// A flight-envelope limit on a model output (SI): the simulation is refused
// when the output leaves [lower, upper].
struct EnvelopeLimit {
  std::string output;
  double lower = 0, upper = 0;
  int line = 0;
};

struct ManeuverSpec {
  std::string path;
  std::string model_file;
  std::string truth_table;  // empty: the model file's values
  double duration = 10.0;
  double sample_rate = 50.0;
  std::vector<std::pair<std::string, double>> initial_state;
  std::vector<std::pair<std::string, SignalSpec>> inputs;
  std::vector<SensorSpec> channels;
  std::vector<EnvelopeLimit> envelope;  // envelope: {alpha: [-0.3, 0.6], ...}
};

ManeuverSpec ReadManeuverFile(const std::string& path);

}  // namespace flightid

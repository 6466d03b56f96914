// Maneuver files: what `flightid simulate` flies and records. YAML, paths
// relative to the file:
//
// clang-format off
// Example (datasets/flights/nt33a-longitudinal-3211/maneuver.yaml):
//
//   model: ../../models/nt33a_longitudinal_body.yaml
//   truth: ../../aircraft/nt33a/derivatives.csv  # parameter values by name (else the model's)
//   duration: 30                                 # s
//   sample_rate: 50                              # Hz
//   initial_state: {u: 0, w: 0}                  # SI, others 0
//   inputs:
//     de: {signal: 3211, start: 2, time_unit: 0.9, amplitude: 1.5, unit: deg}
//   channels:                                    # recorded: model inputs and outputs
//     alpha: {column: alpha_deg, unit: deg, noise: 0.1, bias: 0.05}
//     de: {column: elevator_deg, unit: deg, noise: 0.02}
// clang-format on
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
//
// An accelerometer away from the c.g. (body axes, m, the model's output being
// the specific force at the c.g. in m/s^2 and the model having states p q r):
//     ax: {column: ax_g, unit: g, at: [1.2, 0.1, -0.3]}
// records a + w' x r + w x (w x r) (Klein & Morelli 2006, eq. 10.19).
//
// The inputs are linear between samples unless `interpolation: zoh` holds
// each sample to the next. The integrator (default rk4, the fixed step
// 1/sample_rate) may be the
// adaptive Dormand-Prince pair (flightid/simulate/adaptive_simulation.h):
//   integrator: {method: rk45, relative_tolerance: 1e-9,
//                absolute_tolerance: 1e-12}
// and the model inputs u, v, w (p, q, r) given under turbulence.inputs
// receive Dryden gusts (flightid/simulate/turbulence.h), from their own
// random stream of the seed:
//   turbulence: {intensity: moderate, altitude: 150, airspeed: 104.67,
//                span: 14.5, inputs: {u: ug, v: vg, w: wg, p: pg}}
// or, for any altitude, sigma: 1.5 (m/s) and length: 533 (m) in place of
// intensity and altitude (sigma_u, sigma_v, sigma_w, length_u, ... each).
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "flightid/inputs/signals.h"
#include "flightid/simulate/adaptive_simulation.h"
#include "flightid/simulate/turbulence.h"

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
  bool offset = false;      // an accelerometer at `position` (body axes, m)
  double position[3] = {0, 0, 0};
  int axis = 0;  // of the accelerometer: 0 x, 1 y, 2 z (axis:, else the
                 // last letter of the name)
  int line = 0;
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
  // How the recorded inputs are read between samples (interpolation: linear
  // or zoh).
  InputInterpolation interpolation = InputInterpolation::kLinear;
  // Set when `flightid simulate --aircraft` replaced the file's model.
  std::string aircraft_override;
  bool adaptive = false;  // integrator: rk45
  AdaptiveStepOptions tolerances;
  bool turbulent = false;
  DrydenTurbulence turbulence;
  // Gust component (0..5: u v w p q r) -> model input name.
  std::vector<std::pair<int, std::string>> gust_inputs;
  std::string Describe() const;  // the integrator and turbulence settings
};

ManeuverSpec ReadManeuverFile(const std::string& path);

}  // namespace flightid

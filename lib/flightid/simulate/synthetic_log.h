// Flight-test-like logs from a model file: `flightid simulate`. The model is
// flown with the maneuver's input signals (RK4 at the sample step, inputs
// linear between samples, flightid/simulate/model_simulation.h) and recorded by
// sensors with white Gaussian noise and a bias, in the channel's unit. Noise
// comes from a 64-bit Mersenne Twister through Box-Muller, both fully
// specified, so the same seed gives byte-identical output on every platform.
#pragma once

#include <string>

#include "flightid/core/parameter_set.h"
#include "flightid/io/flight_log.h"
#include "flightid/simulate/maneuver_file.h"

namespace flightid {

struct SyntheticLog {
  // time_s, then the recorded columns in their units, as the recorder holds
  // them (full precision; NaN where a sample dropped out). Code that fits
  // simulated flights (Monte Carlo) takes this, not the text.
  io::FlightLog log;
  // The parameters flown (model order).
  ParameterSet truth;
  // The truth as a derivative table (name,value,unit,note) with every setting
  // of the flight in comment lines: what `flightid simulate` writes beside the
  // log.
  std::string truth_table;
  int samples() const { return static_cast<int>(log.rows()); }
};

// `parameters`, when given, are the values flown (e.g. a fit's estimates:
// flightid simulate --parameters=DIR), matched by name; otherwise the
// maneuver's truth table, else the model file's values. Throws InputError for
// names the model does not have, NumericalError when the simulation diverges
// (naming the time).
SyntheticLog GenerateSyntheticLog(const ManeuverSpec& maneuver,
                                  unsigned long long seed,
                                  const ParameterSet* parameters = nullptr,
                                  const std::string& parameters_source = "");

// The log as CSV: header "time_s,<columns>", one row per sample, every value
// with 9 significant digits, a dropped sample as an empty cell. The same seed
// gives the same bytes.
std::string SyntheticLogCsv(const SyntheticLog& log);

}  // namespace flightid

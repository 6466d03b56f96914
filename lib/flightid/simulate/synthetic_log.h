// Flight-test-like logs from a model file: `flightid simulate`. The model is
// flown with the maneuver's input signals (RK4 at the sample step, inputs
// linear between samples, flightid/simulate/model_simulation.h) and recorded by
// sensors with white Gaussian noise and a bias, in the channel's unit. Noise
// comes from a 64-bit Mersenne Twister through Box-Muller, both fully
// specified, so the same seed gives byte-identical output on every platform.
#pragma once

#include <string>

#include "flightid/simulate/maneuver_file.h"

namespace flightid {

struct SyntheticLog {
  std::string csv;    // header "time_s,<columns>", then one row per sample
  std::string truth;  // derivative-table CSV (name,value,unit,note) of the
                      // parameters flown, with every setting in comment lines
  int samples = 0;
};

// Throws InputError for names the model does not have, NumericalError when the
// simulation diverges (naming the time).
SyntheticLog GenerateSyntheticLog(const ManeuverSpec& maneuver,
                                  unsigned long long seed);

}  // namespace flightid

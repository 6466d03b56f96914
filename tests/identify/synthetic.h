// Test adapter over flightid/identify/synthetic_experiment.h: model files named
// relative to the source tree.
#pragma once

#include <string>
#include <vector>

#include "flightid/identify/synthetic_experiment.h"

namespace flightid::testing {

struct SyntheticOptions {
  std::string model_file;  // relative to the source tree
  std::vector<double> truth, start, noise_sigma;
  int segments = 1;
  double duration_s = 20.0;
  double dt = 0.04;
  unsigned seed = 1;
  bool estimate_initial_state = false;
  std::string input = "3211";
  double amplitude = 0.02;
  std::vector<double> initial_state, input_offset, input_scale;
};

Experiment MakeSyntheticExperiment(const SyntheticOptions& options);

}  // namespace flightid::testing

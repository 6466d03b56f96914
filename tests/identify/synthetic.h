// Synthetic flights for identification tests: simulate a model file from known
// parameters with a known input, add white Gaussian noise of known sigma, and
// hand back an Experiment whose start values are offset from the truth.
#pragma once

#include <random>
#include <string>
#include <vector>

#include "flightid/identify/experiment.h"

namespace flightid::testing {

// A 3-2-1-1 sequence of amplitude `amplitude` and time unit `unit_s`, starting
// at `start_s`.
double Input3211(double t, double start_s, double unit_s, double amplitude);

struct SyntheticOptions {
  std::string model_file;           // a model file of datasets/models
  std::vector<double> truth;        // all parameters, model order
  std::vector<double> start;        // start values (empty: truth)
  std::vector<double> noise_sigma;  // per model output
  int segments = 1;
  double duration_s = 20.0;
  double dt = 0.04;
  unsigned seed = 1;
  bool estimate_initial_state = false;
};

Experiment MakeSyntheticExperiment(const SyntheticOptions& options);

}  // namespace flightid::testing

// Synthetic experiments for identification studies (tests, benchmarks, Monte
// Carlo): a model flown from known parameters with a known input, white
// Gaussian measurement noise of known sigma, and start values offset from the
// truth. The input of input i in segment s is a 3-2-1-1 of time unit 0.35 + 0.1
// i s starting at 1 + 0.7 i + 0.3 s s (amplitude 0.02 in SI), so inputs and
// segments are not collinear.
#pragma once

#include <string>
#include <vector>

#include "flightid/core/model_definition.h"
#include "flightid/identify/experiment.h"

namespace flightid {

struct SyntheticExperimentOptions {
  ModelDefinition model;
  std::vector<double> truth;        // all parameters, model order
  std::vector<double> start;        // start values (empty: the truth)
  std::vector<double> noise_sigma;  // per model output, SI
  int segments = 1;
  double duration_s = 20.0;
  double dt = 0.04;
  unsigned long long seed = 1;
  bool estimate_initial_state = false;
  double amplitude = 0.02;
  // Absolute-state models (nonlinear): the trim state x0 each segment starts
  // from (empty: zero), the trim inputs the signals are added to (empty: zero)
  // and a scale per input multiplying the signal (empty: one).
  std::vector<double> initial_state, input_offset, input_scale;
  // "3211" (steps), or "multisine": smooth Schroeder multisines from 0.1 to 1
  // Hz, input i of segment s on harmonics i+1+s, stepping by the number of
  // inputs, of 1/duration.
  std::string input = "3211";
};

// 3-2-1-1 of amplitude a and time unit T starting at t0
// (flightid/inputs/signals.h).
double Synthetic3211(double t, double t0, double T, double a);

// Every model output is fitted; a state is measured by the output of the same
// name, if any. Throws InputError when sizes disagree with the model.
Experiment MakeSyntheticExperiment(const SyntheticExperimentOptions& options);

}  // namespace flightid

// Output error with artificial stabilization ("stabilized output error";
// Jategaonkar 2015, sec. 9.6; Klein & Morelli 2006, sec. 6.6): for an
// aircraft whose open-loop model diverges over the record.
//
// The measured states x_m are fed back into the simulated ones with a gain,
//
//   x' = f(x, u, theta) + K (x_m - x),   K = k I on the measured states,
//
// so the simulated states are pulled to the data and stay bounded for every
// theta on the way whenever k exceeds the model's largest unstable real part.
// At k > 0 the estimates are biased: K adds -k to the diagonal of A, and the
// fit shares the damping between the model and the gain. The gain is
// therefore removed by continuation: stages at k, k/4, k/16, each starting
// from the last one's estimates, then plain output error on the model itself
// (with the experiment's multiple-shooting choice), which is the result.
//
// The stabilized model is the experiment's model with, for each measured
// state x, an input `stabilizer_x` (the measured x) and a fixed parameter
// `stabilizer_gain_x` (1/s) added to its equation: compiled once, its gains
// changed as parameter values. It needs every state measured (as equation
// error does); use multiple shooting where a state is not.
#pragma once

#include "flightid/core/fit_summary.h"
#include "flightid/core/parameter_set.h"
#include "flightid/identify/experiment.h"
#include "flightid/identify/output_error.h"

namespace flightid {

struct StabilizedOutputErrorOptions {
  // The first gain k, 1/s; 0: twice the largest unstable real part of the
  // start model's and the equation-error model's linearizations, at least
  // 1 1/s.
  double gain = 0.0;
  // Stages with k > 0 before the gain is removed.
  int stages = 3;
  // k is divided by this between stages.
  double reduction = 4.0;
  bool IsValid(std::string* why) const;
};

// The experiment's model stabilized at gain k (above): the same segments
// with the measured states appended to the inputs, and its parameters the
// experiment's with the gains appended (fixed at k). Throws InputError when a
// state is not measured in every segment.
Experiment StabilizedExperiment(const Experiment& experiment, double gain);

// The continuation above; the summary is the final plain fit's, with a
// warning listing the stages (gain, N/2 ln det R) and method
// kStabilizedOutputError. Throws as EstimateOutputError.
FitSummary EstimateStabilizedOutputError(
    const Experiment& experiment,
    const ParameterSet& start,
    const OutputErrorOptions& options,
    const StabilizedOutputErrorOptions& stabilization = {});

}  // namespace flightid

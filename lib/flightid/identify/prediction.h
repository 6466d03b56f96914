// Prediction: the identified model flown through maneuvers that were not used
// in the fit, with the same fit metrics (flightid/identify/fit_metrics.h). The
// parameter values come from a fit (FitSummary::FittedParameters), matched to
// the experiment's model by name; each segment starts from its experiment's
// initial state (first sample or given; an "estimate" initial state is taken
// from the first samples where mapped, else zero). Channels with an estimated
// shift are shifted by the kShift entries of the parameters ("shift_de"), or
// by their start values.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "flightid/core/parameter_set.h"
#include "flightid/identify/fit_metrics.h"
#include "flightid/simulate/model_simulation.h"

namespace flightid {

struct PredictionSummary {
  std::vector<std::string> output_names, output_units;
  std::vector<OutputFit> fits;
  std::vector<Eigen::MatrixXd> model_outputs;  // per segment
  std::vector<std::string>
      parameters_not_given;  // model parameters kept at the model file's value
};

// Throws NumericalError when the simulation diverges (naming the segment and
// time).
PredictionSummary Predict(
    const Experiment& experiment,
    const ParameterSet& parameters,
    InputInterpolation interpolation = InputInterpolation::kLinear);

// The table `flightid predict` prints: per segment and output the rms, Theil,
// R^2, whiteness and the largest residual-input correlation.
std::string FormatPrediction(const PredictionSummary& prediction);

}  // namespace flightid

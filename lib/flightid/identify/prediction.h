// Prediction: the identified model flown through maneuvers that were not used
// in the fit, with the same fit metrics (flightid/identify/fit_metrics.h). The
// parameters come from a fit (by name); each segment starts from its
// experiment's initial state (first sample or given; an "estimate" initial
// state is taken from the first samples where mapped, else zero).
#pragma once

#include <Eigen/Core>
#include <map>
#include <string>
#include <vector>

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
    const std::map<std::string, double>& parameters,
    InputInterpolation interpolation = InputInterpolation::kLinear);

}  // namespace flightid

// `flightid predict`: the identified model flown through maneuvers the fit did
// not use (flightid/identify/prediction.h), with the estimates of a fit.
#pragma once

#include <string>

#include "flightid/identify/experiment.h"
#include "flightid/identify/prediction.h"
#include "flightid/pipeline/fitted_model.h"

namespace flightid {

// The values a fit's model is flown with: its model parameters and its
// estimated channel shifts (FitSummary::FittedParameters and the kShift
// estimates).
ParameterSet PredictionParameters(const FittedModel& fitted);
// The same for flying `experiment`'s model, which must have every parameter
// the fit estimated: else InputError naming `flag` (the option that gave the
// fit's folder) and the first parameter it lacks.
ParameterSet PredictionParametersFor(const FittedModel& fitted,
                                     const Experiment& experiment,
                                     const std::string& flag);

// `experiment` is loaded from its file; its model must name the fit's
// parameters (the others keep the model file's values and are listed).
PredictionSummary PredictWithFit(const FittedModel& fitted,
                                 const Experiment& experiment);

}  // namespace flightid

#include "flightid/pipeline/predict_pipeline.h"

namespace flightid {

PredictionSummary PredictWithFit(const FittedModel& fitted,
                                 const Experiment& experiment) {
  // The model parameters and the estimated channel shifts of the fit.
  ParameterSet values = fitted.fit.FittedParameters();
  for (const auto& est : fitted.fit.estimates) {
    if (est.kind == ParameterKind::kShift) values.Add(est);
  }
  return Predict(experiment, values, experiment.spec.fit.interpolation);
}

}  // namespace flightid

#include "flightid/pipeline/predict_pipeline.h"

namespace flightid {

ParameterSet PredictionParameters(const FittedModel& fitted) {
  ParameterSet values = fitted.fit.FittedParameters();
  for (const auto& est : fitted.fit.estimates) {
    if (est.kind == ParameterKind::kShift) values.Add(est);
  }
  return values;
}

PredictionSummary PredictWithFit(const FittedModel& fitted,
                                 const Experiment& experiment) {
  return Predict(experiment, PredictionParameters(fitted),
                 experiment.spec.fit.interpolation);
}

}  // namespace flightid

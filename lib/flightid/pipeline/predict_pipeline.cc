#include "flightid/pipeline/predict_pipeline.h"

#include "flightid/core/error.h"

namespace flightid {

ParameterSet PredictionParameters(const FittedModel& fitted) {
  ParameterSet values = fitted.fit.FittedParameters();
  for (const auto& est : fitted.fit.estimates) {
    if (est.kind == ParameterKind::kShift) values.Add(est);
  }
  return values;
}

ParameterSet PredictionParametersFor(const FittedModel& fitted,
                                     const Experiment& experiment,
                                     const std::string& flag) {
  for (const auto& e : fitted.fit.estimates) {
    if (e.kind == ParameterKind::kModel && e.free &&
        experiment.model->FindParameter(e.name) < 0)
      throw InputError(flag + ": the fit is of " +
                       fitted.fit.experiment.model_file + " and estimated '" +
                       e.name + "', which the experiment's model " +
                       experiment.spec.model_file +
                       " does not have: give a fit of that model");
  }
  return PredictionParameters(fitted);
}

PredictionSummary PredictWithFit(const FittedModel& fitted,
                                 const Experiment& experiment) {
  return Predict(experiment, PredictionParameters(fitted),
                 experiment.spec.fit.interpolation);
}

}  // namespace flightid

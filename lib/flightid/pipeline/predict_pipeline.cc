#include "flightid/pipeline/predict_pipeline.h"

namespace flightid {

PredictionSummary PredictWithFit(const FittedModel& fitted,
                                 const Experiment& experiment) {
  return Predict(experiment, fitted.fit.FittedParameters(),
                 experiment.spec.fit.interpolation);
}

}  // namespace flightid

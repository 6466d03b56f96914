// The files `flightid fit` writes (flightid/identify/output_error.h):
//   estimates.csv      name, kind, segment, value, unit, standard error,
//   corrected standard error,
//                      start value, free/fixed, identifiable, at bound
//   fit.json           everything: options, R, the correlation matrix,
//   convergence history,
//                      fit metrics per output and segment, warnings
//   timehistories.csv  per segment and sample: time, inputs, measured and model
//   outputs, residuals
#pragma once

#include <string>

#include "flightid/core/json_writer.h"
#include "flightid/identify/output_error.h"
#include "flightid/identify/prediction.h"

namespace flightid {

std::string EstimatesCsv(const OutputErrorSummary& summary);
std::string FitJson(const Experiment& experiment,
                    const OutputErrorSummary& summary);
std::string TimeHistoriesCsv(const Experiment& experiment,
                             const OutputErrorSummary& summary);
// prediction.json: the fit metrics of a prediction
// (flightid/identify/prediction.h).
std::string PredictionJson(const Experiment& experiment,
                           const std::string& fit_dir,
                           const PredictionSummary& prediction);
void WriteFitMetrics(JsonWriter& json, const OutputFit& fit);

}  // namespace flightid

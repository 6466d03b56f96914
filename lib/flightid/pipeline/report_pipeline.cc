#include "flightid/pipeline/report_pipeline.h"

#include <optional>

#include "flightid/core/error.h"
#include "flightid/io/fit_files.h"
#include "flightid/pipeline/predict_pipeline.h"
#include "flightid/pipeline/validate_pipeline.h"

namespace flightid {

IdentificationReport ReportFit(const FittedModel& fitted,
                               const ReportOptions& options) {
  ReportInputs in;
  in.fit = &fitted.fit;
  in.model = &fitted.model->definition();
  in.folder = fitted.folder;
  FitSummary fit_with_notes;  // the fit, plus what the report found
  std::optional<FitValidation> validation;
  std::optional<FittedModes> modes;
  std::vector<std::string> notes = fitted.notes;
  std::string reference = options.reference;
  double sigma_limit = options.sigma_limit > 0 ? options.sigma_limit : 3.0;
  if (reference.empty() && options.use_folder_requests) {
    if (auto r = io::ReadValidationRequest(fitted.folder)) {
      reference = r->reference;
      if (!(options.sigma_limit > 0)) sigma_limit = r->sigma_limit;
    }
  }
  try {
    if (!reference.empty()) {
      validation = ValidateFit(fitted, reference, {sigma_limit});
      in.validation = &validation->report;
      in.modes = &validation->modes;
    } else {
      modes = ModesOf(fitted, OperatingPointOf(fitted));
      in.modes = &*modes;
    }
  } catch (const NumericalError& e) {
    notes.push_back(std::string("no modes: ") + e.what());
  }
  std::optional<ReportPrediction> prediction;
  std::string experiment = options.prediction_experiment;
  if (experiment.empty() && options.use_folder_requests) {
    if (auto p = io::ReadPredictionRequest(fitted.folder)) experiment = *p;
  }
  if (!experiment.empty()) {
    const PredictionSummary p =
        PredictWithFit(fitted, LoadExperiment(experiment));
    prediction = ReportPrediction{experiment, p.fits};
    in.prediction = &*prediction;
  }
  if (!notes.empty()) {
    fit_with_notes = fitted.fit;
    for (const auto& n : notes) fit_with_notes.warnings.push_back(n);
    in.fit = &fit_with_notes;
  }
  return BuildIdentificationReport(in);
}

}  // namespace flightid

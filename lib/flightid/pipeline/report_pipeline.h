// `flightid report DIR`: the HTML report of a fit's folder. The fit is read
// back (flightid/io/fit_files.h); the modes of the identified model are
// computed at its operating point; what `flightid validate` and `flightid
// predict` recorded in DIR (validation.json, prediction.json) is done again
// from the same inputs, so the report and those files cannot disagree. With a
// frequency band in the fit's experiment the report has the Bode plots of the
// data, the identified model and (when asked) an equivalent system.
#pragma once

#include <optional>
#include <string>

#include "flightid/pipeline/fitted_model.h"
#include "flightid/pipeline/frequency_response_pipeline.h"
#include "flightid/report/html_report.h"

namespace flightid {

struct ReportOptions {
  // A reference table to validate against (empty: the one validation.json
  // names, if any).
  std::string reference;
  double sigma_limit = 0;  // 0: validation.json's, else 3
  // The experiment of a prediction (empty: the one prediction.json names).
  std::string prediction_experiment;
  // Take the requests recorded in the folder (validation.json,
  // prediction.json); false for a fit that has just been made, whose folder
  // still holds those of the fit it replaces.
  bool use_folder_requests = true;
  // Bode plots (flightid/pipeline/frequency_response_pipeline.h): drawn when
  // the fit's experiment has a frequency band (fit: band:) or an equivalent
  // system is asked for, from the fit's time histories, against the
  // identified model. A frequency-domain fit without a request gets the
  // equivalent system of its most coherent pair in the 1/2 (short-period)
  // form of MIL-STD-1797A, 0.1-10 rad/s.
  std::optional<EquivalentSystemRequest> equivalent;
};

IdentificationReport ReportFit(const FittedModel& fitted,
                               const ReportOptions& options = {});

}  // namespace flightid

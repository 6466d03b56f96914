// Validation of identified derivatives against a reference table (wind tunnel,
// handbook, or the truth of a simulated flight), and of the identified model's
// modes against published modal values.
//
// Derivatives: per name present in both, the difference d = estimate -
// reference, the combined standard deviation s = sqrt(sigma_est^2 +
// sigma_ref^2) (sigma_ref from the table's `sigma` column, 0 when absent), d/s
// and d/reference. Rule: |d| <= the table's `tolerance` when given, else |d| <
// 3 s. Units are converted through SI; a dimension mismatch is an error. Names
// in only one of the two are listed, not ignored. Modes: those of the
// identified model at its operating point, with first-order confidence
// intervals from the covariance (flightid/modes/fitted_modes.h); each
// published `mode.*` value of the table is compared, in % and in sigma.
//
// Validation takes the typed fit (flightid/core/fit_summary.h), its modes and
// the reference table, and reads no file (the pipeline,
// flightid/pipeline/validate_pipeline.h, loads them).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "flightid/core/fit_summary.h"
#include "flightid/io/parameter_table.h"
#include "flightid/modes/fitted_modes.h"

namespace flightid {

struct DerivativeCheck {
  std::string name, unit;
  double estimate = 0, sigma = 0, reference = 0, reference_sigma = 0,
         tolerance = 0;
  bool has_tolerance = false;
  double difference = 0, sigmas = 0, relative = 0;
  bool pass = false;
  int line = 0;  // of the reference table
};

struct ModeCheck {
  std::string mode, quantity, unit;
  double estimate = 0, sigma = 0, reference = 0;
  double relative = 0, sigmas = 0;
  std::string source;  // "published (table line N)"
};

struct IdentifiedMode {
  ModeWithUncertainty mode;
  std::string model;
};

struct ValidationReport {
  std::string reference_path, fit_dir;
  double sigma_limit = 3.0;
  std::vector<DerivativeCheck> derivatives;
  std::vector<IdentifiedMode> modes;
  std::vector<ModeCheck> mode_checks;
  std::vector<std::string> unmatched_estimates, unmatched_reference, notes;
  int passed() const;
  int failed() const;
  std::string FormatText() const;
  // validation.json; `folder` is where it will be written (the reference's
  // path is made relative to it).
  std::string ToJson(const std::string& folder) const;
};

struct ValidationOptions {
  // Pass when |estimate - reference| is below this many combined sigma (a
  // table's tolerance column overrides it for its rows).
  double sigma_limit = 3.0;
  bool IsValid(std::string* why) const;
};

// `fit_label` names the fit in the report (its folder); `modes` are the
// identified model's (ModesOfFit). Throws InputError when a name has
// different dimensions in the fit and the table.
ValidationReport Validate(const FitSummary& fit,
                          const std::string& fit_label,
                          const FittedModes& modes,
                          const io::ParameterTable& reference,
                          const ValidationOptions& options = {});

}  // namespace flightid

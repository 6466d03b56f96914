// Validation of identified derivatives against a reference table (wind tunnel,
// handbook, or the truth of a simulated flight), and of the identified model's
// modes against published modal values.
//
// Derivatives: per name present in both, the difference d = estimate -
// reference, the combined standard deviation s = sqrt(sigma_est^2 +
// sigma_ref^2) (sigma_ref from the table's `sigma` column, 0 when absent), d/s
// and d/reference. Rule: |d| <= the table's `tolerance` when given, else |d| <
// 3 s. Units are converted through SI; a dimension mismatch is an error. Names
// in only one of the two are listed, not ignored. Modes: the model file is
// linearized at the estimates (flightid/models/linearize.h) and its modes get
// first-order confidence intervals from the covariance
// (flightid/modes/mode_uncertainty.h); each published `mode.*` value of the
// table is compared, in % and in sigma.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "flightid/identify/output_error.h"
#include "flightid/modes/mode_uncertainty.h"

namespace flightid {

// What `flightid fit --out=DIR` wrote, read back from DIR/fit.json.
struct FitResult {
  std::string dir, model_file, experiment;
  bool converged = false;
  std::vector<EstimatedParameter> estimates;
  std::vector<std::string>
      covariance_names;  // free values, "name" or "name@segment"
  Eigen::MatrixXd covariance;
};
FitResult ReadFitResult(const std::string& dir);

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
  std::string ToJson() const;
};

ValidationReport Validate(const FitResult& fit,
                          const std::string& reference_table,
                          double sigma_limit = 3.0);

}  // namespace flightid

// The result of an identification, whatever the method (Ceres'
// Solver::Summary; COLMAP's Reconstruction): the estimates with their
// covariance, the noise covariance R, the fit metrics and time histories of
// every segment, how and why the solver stopped, and where it all came from
// (the experiment as used, with the SHA-256 of every input file).
//
// Estimators (flightid/identify/) fill the numerical part; the pipeline
// (flightid/pipeline/fit_pipeline.h) adds the data and the provenance; one
// module (flightid/io/fit_files.h) writes it as fit.json, estimates.csv and
// timehistories.csv and reads it back; validation, reports, prediction, modes
// and Monte Carlo take this type and read no files of their own.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "flightid/core/experiment_spec.h"
#include "flightid/core/fit_options.h"
#include "flightid/core/parameter_set.h"

namespace flightid {

// Fit quality of one output in one segment (Klein & Morelli 2006, sec. 5.5
// and 6.6; Jategaonkar 2015, sec. 10.2), computed by
// flightid/identify/fit_metrics.h:
//   rms = sqrt(sum v^2 / N),  v = z - y
//   Theil U = rms / (sqrt(sum z^2 / N) + sqrt(sum y^2 / N)), 0 (perfect) .. 1
//   R^2 = 1 - sum v^2 / sum (z - mean z)^2
//   whiteness: the fraction of residual autocorrelation lags 1..L outside
//   +-2/sqrt(N) (about 5 % for white residuals)
//   residual-input correlation: the largest |normalized cross-correlation|
//   between the residual and any input over lags -L..L, against the same
//   bound (a model that misses an input's effect leaves it in the residual)
struct OutputFit {
  std::string segment, output, unit;
  int samples = 0;
  double rms = 0;                    // output unit
  double theil = 0;                  // -
  double r_squared = 0;              // -
  double whiteness_outside = 0;      // fraction of lags outside the band
  int lags = 0;                      // L
  double max_input_correlation = 0;  // -
  std::string most_correlated_input;
  double correlation_bound = 0;  // 2/sqrt(N)
};

// One noise relaxation of output error.
struct RelaxationStep {
  int solver_iterations = 0;
  // Steps the solver tried and rejected: a higher cost, or a simulation that
  // was not finite there (the region shrinks and the step is retried).
  int rejected_steps = 0;
  double cost = 0;   // 1/2 sum v^T R^-1 v with the R of this step
  double det_r = 0;  // det of the R estimated after the step
};

// The estimate of one unknown (a model parameter, or a segment's initial
// state or bias).
struct EstimatedParameter : Parameter {
  double start = 0;           // SI
  double standard_error = 0;  // Cramer-Rao bound; NaN when not identifiable,
                              // 0 when fixed
  double corrected_standard_error = 0;  // for colored residuals (Morelli &
                                        // Klein 1997); NaN if not computed
  bool at_bound = false;
  bool identifiable = true;

  // The parameter before estimation: value = start, sigma NaN when free, 0
  // when fixed.
  static EstimatedParameter Declared(const Parameter& parameter);
};

// Why the estimator stopped (Ceres' TerminationType).
enum class FitTermination {
  kConverged,      // "converged": the convergence test was met
  kNoConvergence,  // "no_convergence": an iteration or relaxation limit
  kFailure,        // "failure": the solver failed (a diverging simulation...)
  // "failed_check": the solver converged, but a check of the result against
  // the data failed (flightid/identify/cross_check.h): the message names it.
  // The estimates are kept, and `flightid fit` exits 1.
  kFailedCheck,
};
std::string ToString(FitTermination termination);
bool FromString(std::string_view name, FitTermination* termination);

// The data and model outputs of one segment.
struct SegmentTimeHistory {
  std::string name, file;
  double dt = 0;             // s
  std::vector<double> time;  // s
  Eigen::MatrixXd inputs;    // samples x model inputs, SI
  Eigen::MatrixXd measured;  // samples x fitted outputs, SI
  Eigen::MatrixXd model;     // samples x fitted outputs, SI
  // The state the fit started the segment from (given, first sample, or
  // estimated), SI, model order.
  Eigen::VectorXd initial_state;
  int samples() const { return static_cast<int>(model.rows()); }
};

// An input of the fit and its SHA-256 at the time of the fit.
struct FileRecord {
  std::string role;  // "experiment", "model", "data"
  std::string path;
  std::string sha256;
};

// rho_ab = C_ab / sqrt(C_aa C_bb) (NaN where a variance is 0).
Eigen::MatrixXd CorrelationFromCovariance(const Eigen::MatrixXd& covariance);

struct FitSummary {
  FitMethod method = FitMethod::kOutputError;
  FitTermination termination = FitTermination::kNoConvergence;
  std::string message;  // why it stopped, in words
  int relaxations = 0;
  int solver_iterations = 0;
  double wall_time_s = 0;

  // Every model parameter (model order), then the per-segment unknowns.
  std::vector<EstimatedParameter> estimates;
  // The free estimates, in covariance order (indices into `estimates`).
  std::vector<int> free_indices;
  // Of the free estimates (SI^2); NaN rows and columns for the
  // unidentifiable ones. Stored as estimated, never rebuilt.
  Eigen::MatrixXd covariance;

  std::vector<std::string> output_names, output_units;
  std::vector<std::string> input_names, input_units;
  Eigen::VectorXd noise_variance;  // R diagonal, per fitted output (SI^2)
  std::vector<RelaxationStep> history;
  std::vector<OutputFit> fits;  // per segment and output
  std::vector<SegmentTimeHistory> segments;
  std::vector<std::string> warnings;
  // What the method did before the result, as text (the steps of a stepwise
  // regression, where output error's start values came from).
  std::string log;
  RobustLoss robust_loss = RobustLoss::kNone;
  // With a robust loss: the fraction of samples down-weighted below 0.5.
  double downweighted_fraction = 0.0;

  // Provenance, filled by the pipeline: the experiment as used (paths
  // resolved), the model's name, the input files with their checksums, what
  // was done to the data (resampling, shifts), the flightid version.
  ExperimentSpec experiment;
  std::string model_name;
  std::vector<FileRecord> files;
  std::vector<std::string> notes;
  std::string version;
  // When the fit was made (UTC, ISO 8601: "2026-12-17T09:44:17Z") and what
  // made it ("flightid fit exp.yaml --out=DIR", a Python call): the
  // pipeline sets the date, the caller the command line.
  std::string date;
  std::string command_line;

  bool converged() const { return termination == FitTermination::kConverged; }
  // Converged, and every free estimate identifiable.
  bool IsSolutionUsable() const;
  // rho_ab = C_ab / sqrt(C_aa C_bb) of `covariance`.
  Eigen::MatrixXd Correlation() const;
  // The model parameters at their estimates (free and bounds as declared).
  ParameterSet FittedParameters() const;
  // `start` with each model parameter and time shift moved to its estimate
  // (free, bounds and priors as in `start`): where a following fit starts.
  // Only values change; the model stays as compiled.
  ParameterSet MovedTo(const ParameterSet& start) const;
  // The estimate of a model parameter, or null.
  const EstimatedParameter* Find(const std::string& name) const;

  std::string BriefReport() const;
  std::string FullReport() const;
};

}  // namespace flightid

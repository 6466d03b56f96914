// Output-error maximum-likelihood estimation (Maine & Iliff, NASA RP-1168,
// 1986; Jategaonkar, "Flight Vehicle System Identification", 2nd ed., AIAA
// 2015, ch. 4; Klein & Morelli, "Aircraft System Identification", AIAA 2006,
// ch. 6).
//
// For measurement noise covariance R, the negative log-likelihood is, up to
// constants,
//   J = 1/2 sum_k (z_k - y_k)^T R^-1 (z_k - y_k) + N/2 ln det R,
// minimized over the parameters theta (and per-maneuver initial states and
// output biases) with y_k simulated from the measured inputs
// (flightid/simulate/model_simulation.h). R is relaxed: the parameters are
// solved with Ceres (Levenberg-Marquardt) for fixed R, then R = diag((1/N)
// sum_k v_k v_k^T) over all maneuvers, until det R changes by less than the
// convergence tolerance. Sensitivities dy/dtheta come from ceres::Jet through
// the whole simulation: no finite differences.
//
// Each maneuver is one residual block on [shared parameters | its own initial
// states and biases]; Ceres' Schur complement eliminates the per-maneuver
// blocks, so the cost grows linearly with the number of maneuvers.
//
// Uncertainty: Cramer-Rao bounds sqrt(diag(F^-1)), F = sum_k H_k^T R^-1 H_k
// (plus prior information). Parameters the data cannot determine
// (rank-deficient F, |correlation| > 0.95, active bounds) are reported by name.
#pragma once

#include <ceres/ceres.h>

#include <Eigen/Core>
#include <string>
#include <vector>

#include "flightid/identify/experiment.h"
#include "flightid/identify/fit_metrics.h"
#include "flightid/simulate/model_simulation.h"

namespace flightid {

struct OutputErrorOptions {
  ceres::Solver::Options
      solver;  // defaults set by the constructor (LM, DENSE_QR/SCHUR)
  int max_relaxations = 30;   // R updates
  double convergence = 1e-6;  // relative change of det R between relaxations
  bool estimate_noise = true;
  Eigen::VectorXd
      noise_variance;  // per fitted output, when not estimated (SI^2)
  InputInterpolation interpolation = InputInterpolation::kLinear;
  double correlation_warning = 0.95;
  // Lags of the residual autocorrelation used by the colored-residual
  // correction of the standard errors (Morelli & Klein 1997); 0 turns the
  // correction off (reported as NaN).
  int colored_residual_lags = 200;
  // Multiple shooting (Bock & Plitt 1984; for unstable aircraft see Jategaonkar
  // 2015, ch. 9): each maneuver is cut into pieces of `shooting_interval_s`,
  // every piece's initial state is estimated, and continuity residuals w
  // (x_end(piece k) - x0(piece k+1)) tie them together, w = continuity_weight /
  // rms(measured state). kAuto switches to it when the simulation from the
  // start values diverges (non-finite, or an output 10 x its measured range
  // away from the data), and says so; plain output error is then retried from
  // its estimates.
  // Robust estimation against outlying samples (spikes, dropouts): an
  // M-estimator by iteratively reweighted least squares. After each noise
  // relaxation every residual e = v / sigma_j gets the weight psi(e)/e of the
  // loss: Huber min(1, c/|e|), Cauchy 1/(1 + (e/c)^2), with c =
  // robust_scale (1.345 and 2.385 by default: 95 % efficiency for Gaussian
  // noise; Huber 1981, Holland & Welsch 1977); R is re-estimated with those
  // weights. The standard errors are those of the weighted fit.
  enum class RobustLoss { kNone, kHuber, kCauchy };
  RobustLoss robust_loss = RobustLoss::kNone;
  double robust_scale = 0.0;  // 0: the default of the loss
  enum class MultipleShooting { kOff, kAuto, kAlways };
  MultipleShooting multiple_shooting = MultipleShooting::kAuto;
  double shooting_interval_s = 1.0;
  double continuity_weight = 1000.0;
  OutputErrorOptions();
  bool Check(std::string* why) const;
};

struct EstimatedParameter {
  std::string name;
  std::string unit;
  std::string kind = "parameter";  // parameter | initial_state | bias
  std::string segment;             // for initial states and biases
  double start = 0, value = 0;
  double standard_error = 0;  // Cramer-Rao bound; NaN when not identifiable
  double corrected_standard_error =
      0;  // for colored residuals (Morelli & Klein 1997); NaN if not computed
  bool free = true;
  bool at_bound = false;
  bool identifiable = true;
};

// A parameter as declared, before estimation: value = start value, sigma NaN
// when free, 0 when fixed.
EstimatedParameter DeclaredEstimate(const ParameterDeclaration& parameter);

struct RelaxationStep {
  int solver_iterations = 0;
  // Steps the solver tried and rejected: a higher cost, or a simulation that
  // was not finite there (the region shrinks and the step is retried).
  int rejected_steps = 0;
  double cost = 0;   // 1/2 sum v^T R^-1 v with the R of this step
  double det_r = 0;  // det of the R estimated after the step
};

struct OutputErrorSummary {
  // output_error, equation_error or stepwise_regression
  // (flightid/identify/equation_error.h, stepwise_regression.h).
  std::string method = "output_error";
  bool converged = false;
  std::string termination;  // why it stopped
  int relaxations = 0;
  int solver_iterations = 0;
  double wall_time_s = 0;
  std::vector<EstimatedParameter>
      estimates;  // all model parameters, then per-segment values
  std::vector<int> free_indices;  // into estimates, in covariance order
  Eigen::MatrixXd covariance, correlation;  // of the free values
  std::vector<std::string> output_names, output_units;
  Eigen::VectorXd noise_variance;  // R diagonal (SI^2)
  std::vector<RelaxationStep> history;
  std::vector<OutputFit> fits;
  std::vector<Eigen::MatrixXd>
      model_outputs;  // per segment, samples x fitted outputs
  std::vector<std::string> warnings;
  std::string robust_loss = "none";  // none | huber | cauchy
  // With a robust loss: the fraction of samples down-weighted below 0.5.
  double downweighted_fraction = 0.0;

  bool IsSolutionUsable() const;
  std::string BriefReport() const;
  std::string FullReport() const;
};

// Throws InputError for inconsistent options, NumericalError when the start
// values already make the simulation diverge (the message names the segment,
// the time and the state).
OutputErrorSummary EstimateOutputError(const Experiment& experiment,
                                       const OutputErrorOptions& options);

// The options an experiment file asks for.
OutputErrorOptions OutputErrorOptionsFromExperiment(
    const Experiment& experiment);

}  // namespace flightid

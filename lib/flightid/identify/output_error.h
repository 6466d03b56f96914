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
//
// The model is evaluated at a ParameterSet (flightid/core/parameter_set.h):
// the start values, which are free, bounds and priors; the result is a
// FitSummary (flightid/core/fit_summary.h). The stages are in
// flightid/identify/internal/output_error_core.h.
#pragma once

#include <ceres/ceres.h>

#include <Eigen/Core>
#include <string>

#include "flightid/core/fit_options.h"
#include "flightid/core/fit_summary.h"
#include "flightid/core/parameter_set.h"
#include "flightid/identify/experiment.h"
#include "flightid/identify/relaxation_options.h"

namespace flightid {

// How output error iterates on the parameters and the noise covariance R
// (OutputErrorOptions::schedule).
enum class NoiseSchedule {
  kAuto,         // kGaussNewton from a far start, else kRelaxation
  kGaussNewton,  // one Gauss-Newton step per estimate of R
  kRelaxation,   // theta to convergence for each R, then R again
};

// The solver, relaxation, noise and uncertainty settings are those of
// RelaxationOptions (flightid/identify/relaxation_options.h).
struct OutputErrorOptions : RelaxationOptions {
  // Robust estimation against outlying samples (spikes, dropouts): an
  // M-estimator by iteratively reweighted least squares. After each noise
  // relaxation every residual e = v / sigma_j gets the weight psi(e)/e of the
  // loss: Huber min(1, c/|e|), Cauchy 1/(1 + (e/c)^2), with c =
  // robust_scale (1.345 and 2.385 by default: 95 % efficiency for Gaussian
  // noise; Huber 1981, Holland & Welsch 1977); R is re-estimated with those
  // weights. The standard errors are those of the weighted fit.
  RobustLoss robust_loss = RobustLoss::kNone;
  double robust_scale = 0.0;  // 0: the default of the loss
  // Multiple shooting (Bock & Plitt 1984; for unstable aircraft see Jategaonkar
  // 2015, ch. 9): each maneuver is cut into pieces of `shooting_interval_s`,
  // every piece's initial state is estimated, and continuity residuals w
  // (x_end(piece k) - x0(piece k+1)) tie them together, w = continuity_weight /
  // rms(measured state). kAuto switches to it when the simulation from the
  // start values diverges (non-finite, or an output 10 x its measured range
  // away from the data) or when plain output error gives no usable solution,
  // and says so; plain output error is then retried from its estimates.
  MultipleShootingMode multiple_shooting = MultipleShootingMode::kAuto;
  double shooting_interval_s = 1.0;
  double continuity_weight = 1000.0;
  // The iteration on theta and R. kRelaxation: theta solved by Ceres for
  // fixed R, then R = diag((1/N) sum v v^T), until det R changes by less than
  // `convergence` (Iliff & Maine 1976). kGaussNewton (plain output error with
  // R estimated and no robust loss; the others relax): one Gauss-Newton step
  // per R, R re-estimated at every iterate, which minimizes the likelihood
  // with R concentrated out, (N/2) ln det R(theta); the steps are halved
  // until that decreases (Jategaonkar 2015, sec. 4.10-4.11). While the
  // simulation over the whole record fits worse than one restarted from the
  // measured states every restart_interval_s (0: never), the iterations fit
  // the restarted simulation: a start far from the optimum lets a long
  // simulation drift (a slow phugoid), which makes the outputs very
  // nonlinear in theta, and the restarts keep every piece near the data, as
  // the measured initial values of multiple shooting do (Bock & Plitt 1984).
  // Where it stalls the relaxation continues from its last iterate. kAuto
  // chooses between the two by the start values (noise_gauss_newton.cc,
  // ScheduleOf, has the rule and its reasons).
  NoiseSchedule schedule = NoiseSchedule::kAuto;
  double restart_interval_s = 2.0;

  // The options an experiment's fit: block asks for; `experiment` gives the
  // fitted outputs for fit: noise: (InputError when one has no variance).
  static OutputErrorOptions From(const FitOptions& fit,
                                 const Experiment& experiment);
  bool IsValid(std::string* why) const;
};

// Which of output error's paths gave the result (MultipleShootingMode):
// plain output error (from the start values, with or without multiple
// shooting tried on the way), plain output error from the estimates of
// multiple shooting, or the multiple-shooting fit itself (asked for with
// kAlways, or under kAuto because plain output error still diverges from its
// estimates, or gives no usable solution there: an aircraft too unstable
// for one simulation over the record).
enum class OutputErrorPath {
  kPlain,
  kPlainFromMultipleShooting,
  kMultipleShooting,
};

// Output error from `start` (the model parameters: values, free/fixed,
// bounds, priors). Throws InputError for inconsistent options, NumericalError
// when the start values already make the simulation diverge and multiple
// shooting is off or diverges too (the message names the segment, the time
// and the state). `path`, if given, receives the path taken.
FitSummary EstimateOutputError(const Experiment& experiment,
                               const ParameterSet& start,
                               const OutputErrorOptions& options,
                               OutputErrorPath* path = nullptr);
// From the experiment's own parameters (experiment.parameters).
FitSummary EstimateOutputError(const Experiment& experiment,
                               const OutputErrorOptions& options);

}  // namespace flightid

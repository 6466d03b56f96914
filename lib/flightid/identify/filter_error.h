// The filter-error method: maximum likelihood with a Kalman filter in the
// loop, for data with process noise (turbulence) as well as measurement noise
// (Maine & Iliff, NASA TP-1563, 1980, and RP-1168, 1986, ch. 7; Jategaonkar,
// "Flight Vehicle System Identification", 2nd ed., AIAA 2015, ch. 5;
// Jategaonkar & Plaetschke, J. Aircraft 26(4), 1989).
//
// The model
//   x' = f(x, u, theta) + F w,   z_k = h(x_k, u_k, theta) + b + v_k,
// w continuous white noise of unit intensity, v_k white with covariance
// R = diag(R_j), F = diag(F_i) on the states named in `process_noise` (the
// distribution matrix; F_i in (state unit)/sqrt(s)); a term may also name an
// input, whose noise enters through df/du (FilterErrorOptions). The one-step
// predictor is a steady-state Kalman filter at the sample step
// (flightid/identify/cost_functions/filter_cost.h): the prediction is the RK4
// step of the simulation (for an affine model its transition matrices Phi,
// P, Q, g; so F -> 0 is output error), the correction x_hat = x_pred + K nu
// with the innovation nu = z - y_pred, and the gain K from the discrete
// algebraic Riccati equation of the model linearized at each maneuver's
// initial state and mean input (exact for an affine model; for a nonlinear
// one the steady-state gain at the trim, Jategaonkar sec. 5.7, with the
// prediction and the outputs still the nonlinear ones). The negative
// log-likelihood of the innovations is
//   J = 1/2 sum_k nu_k^T B^-1 nu_k + N/2 ln det B,   B = C P C^T + R.
//
// The variant implemented: relaxation, as output error's (Jategaonkar sec.
// 5.5, "relaxation with F-estimation"), with the measurement noise R as the
// relaxed quantity. Each pass is Gauss-Newton (Ceres, Levenberg-Marquardt from
// an undamped start) on theta, F, the initial states and biases for fixed R
// and fixed weighting B (the innovation covariance at the pass's start):
//   min 1/2 sum_k nu_k^T B^-1 nu_k,
// with nu_k through the filter whose gain K(theta, F; R) is recomputed at
// every evaluation (Jets through the Riccati solution). With R fixed the
// pass is a prediction-error problem with a finite optimum in F; no F that a
// pass returns makes the filter incompatible with its own R. Between passes,
// with S = (1/N) sum nu nu^T the innovations' covariance:
//   1. (F, R) -> (sqrt(c) F, c R) with c = tr(B^-1 S) / ny: the gain depends
//      on F F^T / R only, so the innovations stay and this is the exact
//      maximum-likelihood update of the common scale of the noise;
//   2. R_j = S_jj - (C P C^T)_jj: the measurement noise that, added to the
//      predicted-output covariance of the filter, gives the innovation
//      variance found (the compatibility condition between F and R: the
//      filter may not explain more of an output's innovation variance than
//      there is). Where F would leave less than `minimum_noise_fraction` of
//      S_jj, R_j is held there and a warning says so; the next pass lowers F.
//   3. B = C P C^T + R of the filter with the new R is the next weighting.
// The passes end when det B changes by less than `convergence`. With F = 0
// the steps reduce to output error's R = diag(S).
// Why this variant: holding R (not B) in the passes keeps every evaluation a
// consistent Kalman filter (no compatibility violation inside a pass, where
// Jategaonkar's variant with B held needs a heuristic F-correction after each
// iteration, and Maine & Iliff's a constrained Gauss-Newton on K C), and
// step 1 is exact because the gain is invariant to the common scale.
//
// Uncertainty: Cramer-Rao bounds from the innovations, sqrt(diag(M^-1)),
// M = sum_k (d nu_k)^T B^-1 (d nu_k) (Jategaonkar eq. 5.41; the dependence of
// B on theta is neglected, as in the Gauss-Newton passes), and the standard
// errors corrected for colored innovations (Morelli & Klein 1997) as output
// error computes them.
//
// The result is a FitSummary (flightid/core/fit_summary.h) filled as output
// error fills it: estimates with the F appended (ParameterKind::kNoise,
// named F_<state or input>), the covariance in the order [model parameters | F
// | per-segment unknowns], R, the filter's predicted outputs as the model time
// histories and the innovations as residuals with their fit metrics; the
// history's det_r is det B, the innovation covariance.
//
// Unstable aircraft: the filter keeps the prediction bounded, so the method
// fits where output error's simulation diverges (Jategaonkar sec. 9.4).
#pragma once

#include <ceres/ceres.h>

#include <Eigen/Core>
#include <string>
#include <vector>

#include "flightid/core/fit_options.h"
#include "flightid/core/fit_summary.h"
#include "flightid/core/parameter_set.h"
#include "flightid/identify/experiment.h"

namespace flightid {

struct FilterErrorOptions {
  // The solver of each pass; the constructor takes output error's
  // (OutputErrorOptions::solver: Gauss-Newton on the normal equations, the
  // per-segment blocks eliminated by Schur complement).
  ceres::Solver::Options solver;
  // Relaxations (R and weighting updates) at most.
  int max_relaxations = 30;
  // Relative change of det B between relaxations that ends them.
  double convergence = 1e-6;
  // Relax R (the maximum-likelihood estimate); or keep `noise_variance` (SI^2
  // per fitted output).
  bool estimate_noise = true;
  Eigen::VectorXd noise_variance;
  InputInterpolation interpolation = InputInterpolation::kLinear;
  // The process-noise terms by name: a state (x_i' = f_i + F w, F in (state
  // unit)/sqrt(s)) or an input (u_j + F w: a gust input that the data hold at
  // zero, F in (input unit) sqrt(s); the noise then enters as df/du_j, with
  // the correlations between the states the physics gives). Empty: every
  // state the fitted outputs depend on (in the linearization at the first
  // segment's initial state).
  std::vector<std::string> process_noise;
  // Start values of the F, one per term, or empty. NaN or absent: in
  // proportion to std(x_i) for a state (of the state's measured channel, or
  // else of the state simulated from the start values), for an input to the
  // smallest F_j whose column df/du_j gives some state as much (1 SI where
  // nothing moves), all scaled so that the start's filter predicts an output
  // variance C P C^T equal to the measurement noise R on average (a gain of
  // about 1/2: F where the filter starts to matter, not at 0, where the
  // gradient in F vanishes).
  std::vector<double> process_noise_start;
  // Estimate the F_i; or keep them at their start values (a known
  // turbulence level, or F -> 0, which is output error).
  bool estimate_process_noise = true;
  // R_j is not let below this fraction of the innovation variance S_jj (the
  // compatibility condition above).
  double minimum_noise_fraction = 0.01;
  // |correlation| above which a pair of estimates is warned about.
  double correlation_warning = 0.95;
  // Lags of the innovations' autocorrelation in the colored-residual
  // correction; 0 turns it off (reported as NaN).
  int colored_residual_lags = 200;

  FilterErrorOptions();
  // The options of an experiment's fit: block (process_noise names checked
  // against the model's states and inputs: InputError naming the experiment
  // file and line).
  static FilterErrorOptions From(const FitOptions& fit,
                                 const Experiment& experiment);
  bool IsValid(std::string* why) const;
};

// Filter error from `start` (the model parameters: values, free/fixed,
// bounds, priors). Throws InputError for inconsistent options or a model the
// method cannot linearize (a C++ model that is not affine), NumericalError
// when the filter fails at the start values (no stabilizing Riccati solution:
// a state with process noise that no output sees).
FitSummary EstimateFilterError(const Experiment& experiment,
                               const ParameterSet& start,
                               const FilterErrorOptions& options);
// From the experiment's own parameters (experiment.parameters).
FitSummary EstimateFilterError(const Experiment& experiment,
                               const FilterErrorOptions& options);

}  // namespace flightid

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
// prediction and the outputs still the nonlinear ones). The time-varying
// gain of an extended Kalman filter (the covariance propagated and the model
// relinearized at every sample) is not offered: its innovation covariance
// B_k changes from sample to sample, so the likelihood
// sum_k [ln det B_k + nu_k^T B_k^-1 nu_k] has no common weighting to
// concentrate and is no longer a sum of squares for Ceres (below), and its
// Jacobian would carry the n x n covariance recursion and a nested-Jet
// linearization per sample instead of one per maneuver. The negative
// log-likelihood of the innovations is
//   J = 1/2 sum_k nu_k^T B^-1 nu_k + N/2 ln det B,   B = C P C^T + R.
//
// The variant implemented, with both noises estimated (the default): the
// concentrated maximum likelihood. The gain and B depend on F and R only
// through F F^T / R and the common scale (F, R) -> (sqrt(c) F, c R) leaves K
// and the innovations unchanged and multiplies B by c, so J is minimized over
// c in closed form, c = sum_k nu_k^T B^-1 nu_k / (N ny), and what remains,
//   J_c = N ny/2 ln[(det B)^(1/ny) sum_k nu_k^T B^-1 nu_k] + const,
// is a monotone function of the sum of squares
//   sum_k |r_k|^2,   r_k = (det B)^(1/(2 ny)) chol(B)^-1 nu_k,
// with B = C P C^T + R of each evaluation's own filter. One Gauss-Newton /
// Levenberg-Marquardt solve (Ceres) of that sum over theta, the intensities
// q_i = F_i^2 >= 0 (the likelihood is flat in F at F_i = 0, so a step
// projected onto F_i = 0 could not leave it: FilterShared), ln R_j of every
// output but the first (the common scale fixed by holding R_1; each R_j at
// least 1e-6 of its innovation variance, with a warning when it ends there)
// and the initial states and biases, from the start at its optimal common
// scale, with exact Jacobians (Jets through the Riccati solution, B, its
// Cholesky factor and determinant) and, added to the Gauss-Newton normal
// matrix, the expected curvature of the weighting that it lacks
// (filter_cost.h); then c scales F^2 and R.
// The result is the maximum-likelihood estimate of (theta, F, R) of the
// steady-state filter itself (for several maneuvers each weighting carries its
// own det B: exact where the maneuvers share B, as those of an affine model
// do). There is no compatibility condition to enforce: R > 0 by its
// logarithm, and P, K and B come from the Riccati equation of the current F
// and R at every evaluation, so they are always those of a Kalman filter.
// Why this variant: the relaxation of R between passes at fixed weighting
// (below; Jategaonkar sec. 5.5, "relaxation with F-estimation", and the
// F-correction that keeps it compatible) did not converge on the bundled
// Dryden flight (det B still changing by 55 % after 30 relaxations) nor on
// the ATTAS data (R of alpha pressed to its floor). A likely reason (not
// traced in detail): with R and the weighting held, a pass has no term that
// opposes a larger F (the ln det B of J), and the R update afterwards has to
// undo what the pass did; the concentrated form keeps that term in every
// step and converged on both (tests/identify/filter_error_test.cc). It is the
// full likelihood of Maine & Iliff (RP-1168 ch. 5, with every noise
// parameter estimated) made a least-squares problem.
//
// With R given (estimate_noise = false) or F held (process noise fixed, e.g.
// F -> 0, which is output error) the common scale is not free and the
// relaxation is used instead: each pass Gauss-Newton on theta, F, the initial
// states and biases for fixed R and fixed weighting B (the innovation
// covariance at the pass's start),
//   min 1/2 sum_k nu_k^T B^-1 nu_k,
// with nu_k through the filter whose gain K(theta, F; R) is recomputed at
// every evaluation; between passes, with S = (1/N) sum nu nu^T:
//   1. (F, R) -> (sqrt(c) F, c R) with c = tr(B^-1 S) / ny, when F is free;
//   2. R_j = S_jj - (C P C^T)_jj (the compatibility condition between F and
//      R); where F would leave less than `minimum_noise_fraction` of S_jj,
//      R_j is held there and a warning says so;
//   3. B = C P C^T + R of the filter with the new R is the next weighting.
// The passes end when det B changes by less than `convergence`. With F
// fixed these steps are output error's R = diag(S) up to C P C^T.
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
#include "flightid/identify/relaxation_options.h"

namespace flightid {

// The solver, relaxation, noise and uncertainty settings are those of
// RelaxationOptions (flightid/identify/relaxation_options.h); the solver's are
// output error's.
struct FilterErrorOptions : RelaxationOptions {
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

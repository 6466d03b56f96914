// Equation-error identification (linear regression; Klein & Morelli 2006, ch.
// 5; SIDPAC's lesq): for models whose state equations are linear in the free
// parameters,
//   x'_i(t_k) = c_i(x_k, u_k) + sum_j phi_ij(x_k, u_k) theta_j,
// with x and u measured and x' from a smoothed numerical derivative of the
// measured states (5-point least-squares slope, (-2 x_k-2 - x_k-1 + x_k+1 + 2
// x_k+2) / (10 dt)). The regressors phi = df/dtheta and c = f(theta = 0) come
// from the compiled model by automatic differentiation, so no regression is
// written twice; linearity in theta is verified (the regressors must not change
// when theta does) rather than assumed. All state equations are stacked and
// weighted by their residual variance (two passes); standard errors are
// sqrt(diag((Phi^T W Phi)^-1)). The result is the start value of output error
// when the experiment asks for it (fit: start_values: equation_error).
#pragma once

#include "flightid/core/fit_summary.h"
#include "flightid/core/parameter_set.h"
#include "flightid/identify/experiment.h"

namespace flightid {

// Fills the estimates, covariance, warnings and the per-state-equation
// residual variances (noise_variance, with output_names "<state>_dot") of a
// summary; `summary.method` is kEquationError. The free parameters and the
// values of the fixed ones come from `parameters` (model order). Throws
// InputError when a state is not measured or the model is not linear in its
// free parameters.
FitSummary EstimateEquationError(const Experiment& experiment,
                                 const ParameterSet& parameters);
// With the experiment's own parameters.
FitSummary EstimateEquationError(const Experiment& experiment);

// The stacked regression: rows t * states + i hold state equation i at
// interior sample t (all segments), x'_i - c_i = phi_i theta over the free
// parameters `free` (model indices). Throws as EstimateEquationError.
struct EquationRegression {
  Eigen::MatrixXd Phi;
  Eigen::VectorXd Y;
  Eigen::VectorXd Xdot;   // the measured state derivatives, as Y
  Eigen::Index rows = 0;  // samples
  int states = 0;
  std::vector<int> free;
};
EquationRegression BuildEquationRegression(const Experiment& experiment,
                                           const ParameterSet& parameters);

}  // namespace flightid

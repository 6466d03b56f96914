// The options that the maximum-likelihood estimators of the time domain share
// (output error, flightid/identify/output_error.h; filter error,
// flightid/identify/filter_error.h). Both minimize the negative
// log-likelihood by relaxation (Iliff & Maine 1976; Jategaonkar 2015,
// sec. 4.6): a Gauss-Newton fit of the parameters with the noise covariance
// held, then the covariance's closed-form update from the residuals, until its
// determinant settles; and both report Cramer-Rao bounds with the correction
// for colored residuals.
#pragma once

#include <ceres/ceres.h>

#include <Eigen/Core>
#include <string>

#include "flightid/core/fit_options.h"
#include "flightid/identify/experiment.h"

namespace flightid {

struct RelaxationOptions {
  // The solver of each relaxation pass; the constructor sets Gauss-Newton on
  // the normal equations (Levenberg-Marquardt from an undamped start,
  // DENSE_NORMAL_CHOLESKY; the per-segment blocks are eliminated by Schur
  // complement when there are any), 100 iterations, tolerances 1e-12.
  ceres::Solver::Options solver;
  // Noise relaxations (R updates) at most.
  int max_relaxations = 30;
  // Relative change between relaxations of det R (output error) or det B
  // (filter error, the innovation covariance) that ends them.
  double convergence = 1e-6;
  // Relax R (the maximum-likelihood estimate); or keep `noise_variance`.
  bool estimate_noise = true;
  // Per fitted output, when not estimated (SI^2).
  Eigen::VectorXd noise_variance;
  InputInterpolation interpolation = InputInterpolation::kLinear;
  // |correlation| above which a pair of estimates is warned about.
  double correlation_warning = 0.95;
  // Lags of the residual (or innovation) autocorrelation used by the
  // colored-residual correction of the standard errors (Morelli & Klein
  // 1997); 0 turns the correction off (reported as NaN).
  int colored_residual_lags = 200;

  RelaxationOptions();
  // These fields from an experiment's fit: block (`experiment` gives the
  // fitted outputs for fit: noise:, InputError when one has no variance).
  void SetFrom(const FitOptions& fit, const Experiment& experiment);
  bool IsValid(std::string* why) const;
};

}  // namespace flightid

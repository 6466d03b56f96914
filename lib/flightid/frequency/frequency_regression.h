// clang-format off
// Equation error in the frequency domain: complex linear least squares on
// finite Fourier transforms (Klein & Morelli, "Aircraft System
// Identification", AIAA 2006, ch. 7, the frequency-domain equation-error
// method; Morelli, J. Guidance, Control, and Dynamics 23(5), 2000).
//
// At M frequencies w_m the transformed state equation x_i' = a_i^T x + b_i^T u
// is
//   Z(w_m) = X(w_m) theta + v(w_m),        theta = [a_i; b_i] (p real values),
// with X the M x p complex matrix whose columns are the transformed
// regressors (states and inputs) and Z the transform of x_i'. Stacking real
// and imaginary parts gives the real least-squares problem whose solution is
//   theta = [Re(X^H X)]^-1 Re(X^H Z)
// (the normal equations of J(theta) = 1/2 (Z - X theta)^H (Z - X theta)).
//
// Uncertainty. For residuals v_m independent and circular, E|v_m|^2 = sigma^2
// with Re and Im each of variance sigma^2 / 2 (white noise transformed at
// frequencies spaced by 2 pi / T or more, T the record length), the stacked
// problem has 2M real equations of variance s^2 = sigma^2 / 2, estimated by
//   s^2 = (Z - X theta)^H (Z - X theta) / (2M - p),
//   Cov(theta) = s^2 [Re(X^H X)]^-1.
// In terms of the complex residual's variance E|v|^2 = sigma^2 this is
// Cov = (sigma^2 / 2) [Re(X^H X)]^-1: only half of sigma^2 lies along each of
// Re and Im. A covariance written as |v|^2 / (M - p) [Re(X^H X)]^-1 states the
// variances about twice too large. (The Monte Carlo test in
// tests/frequency/frequency_regression_test.cc checks that the scatter of
// theta matches the covariance used here.) At frequencies closer
// than 2 pi / T the residuals are correlated and these bounds are optimistic.
//
// The dependent variable: the transform of x' follows from X by parts,
//   integral_0^T x' e^{-jwt} dt = j w X(w) + x(T) e^{-jwT} - x(0),
// so no numerical derivative is needed; the end terms vanish when the
// maneuver starts and ends at trim, and Klein & Morelli use j w X alone.
// clang-format on
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "flightid/frequency/fourier_transform.h"

namespace flightid {

struct FrequencyRegressionOptions {
  // Above this condition number of Re(X^H X) (scaled to unit diagonal) the
  // summary reports the regressors as (nearly) collinear and not usable.
  double max_condition_number = 1e10;

  bool IsValid(std::string* why) const;
};

struct FrequencyRegressionSummary {
  // Names of the regressors (columns of X), when the caller gave them.
  std::vector<std::string> regressor_names;
  Eigen::VectorXd estimates;        // theta
  Eigen::MatrixXd covariance;       // s^2 [Re(X^H X)]^-1
  Eigen::VectorXd standard_errors;  // sqrt(diag(covariance))
  // s^2 = |Z - X theta|^2 / (2M - p): the variance of the real and of the
  // imaginary part of one residual, in units of Z squared.
  double residual_variance = 0.0;
  Eigen::VectorXcd residuals;  // Z - X theta
  // 1 - |Z - X theta|^2 / |Z|^2.
  double coefficient_of_determination = 0.0;
  double condition_number = 0.0;  // of Re(X^H X) scaled to unit diagonal
  int num_frequencies = 0;
  int num_parameters = 0;
  bool usable = false;
  std::string message;  // why not usable

  bool IsSolutionUsable() const { return usable; }
  std::string BriefReport() const;
  std::string FullReport() const;
};

// Throws InputError when X and Z do not have the same number of rows, are not
// finite, or 2M <= p.
FrequencyRegressionSummary SolveFrequencyRegression(
    const Eigen::MatrixXcd& regressors,
    const Eigen::VectorXcd& dependent,
    const FrequencyRegressionOptions& options = FrequencyRegressionOptions(),
    const std::vector<std::string>& regressor_names = {});

// The transforms of the state derivatives from those of the states (frequency
// x state): Z = j w X, plus x(T) e^{-jwT} - x(0) when `end_terms`, where
// first/last are the states at t = 0 and at the last sample, time last_time_s.
Eigen::MatrixXcd StateDerivativeTransforms(
    const Eigen::MatrixXcd& state_transforms,
    const Eigen::VectorXd& frequencies_rad_per_s,
    const Eigen::VectorXd& first_state,
    const Eigen::VectorXd& last_state,
    double last_time_s,
    bool end_terms);

struct StateEquationRegressionOptions {
  FourierTransformOptions transform;
  // Add x(T) e^{-jwT} - x(0) to j w X (see above).
  bool end_terms = true;
  FrequencyRegressionOptions regression;

  bool IsValid(std::string* why) const;
};

// x' = A x + B u with every entry of A and B free: one regression per state
// equation over the regressors [x_1 .. x_n, u_1 .. u_m].
struct StateEquationEstimate {
  Eigen::MatrixXd A, B;                                // estimates
  Eigen::MatrixXd A_standard_error, B_standard_error;  // Cramer-Rao bounds
  std::vector<FrequencyRegressionSummary> equations;   // one per state
};

// states: N samples x n, inputs: N x m, sampled every sample_period_s.
// Throws InputError for inconsistent sizes or options.
StateEquationEstimate EstimateStateEquations(
    const Eigen::MatrixXd& states,
    const Eigen::MatrixXd& inputs,
    double sample_period_s,
    const Eigen::VectorXd& frequencies_rad_per_s,
    const StateEquationRegressionOptions& options =
        StateEquationRegressionOptions());

}  // namespace flightid

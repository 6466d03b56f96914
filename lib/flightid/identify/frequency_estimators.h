// clang-format off
// Frequency-domain identification of a model file's parameters (Klein &
// Morelli, "Aircraft System Identification", AIAA 2006, ch. 7; Morelli, J.
// Guidance, Control, and Dynamics 23(5), 2000; SIDPAC's fdee and fdoe), on the
// same Experiment, ParameterSet and FitSummary as the time-domain estimators.
//
// Transforms: each maneuver's signals, t measured from its first sample
// (T = (N - 1) dt), are transformed by the finite Fourier integral
// X(w) = integral_0^T x(t) e^{-jwt} dt (flightid/frequency/fourier_transform.h,
// trapezoidal rule by default: Euler sums with the end points at half weight)
// at the analysis frequencies of fit: band: w = 2 pi f, f = k df in [f0, f1],
// f > 0, df = fit: frequency_spacing or the record resolution 1/T. Every
// maneuver's rows are scaled by 1/sqrt(dt T), so that white noise of variance
// r per sample has E|V|^2 = r in every maneuver and they stack with one R.
// Zero frequency is never used: the means there are dominated by trim offsets.
//
// Equation error (method frequency_equation_error). The state equations are
// linear in the free parameters, x'_i = c_i(x, u) + sum_j phi_ij(x, u) theta_j
// (regressors by autodiff, flightid/identify/internal/state_regressors.h;
// the model may be nonlinear in x and u). Transformed, exactly (integration by
// parts, no numerical derivative):
//   j w X_i(w) + x_i(T) e^{-jwT} - x_i(0) - C_i(w) = sum_j Phi_ij(w) theta_j + v_i(w),
// with C_i and Phi_ij the transforms of the signals c_i(t) and phi_ij(t). Every
// state equation of every maneuver is stacked; theta is the complex least
// squares solution, each equation weighted by its residual variance (two
// passes, as flightid/identify/equation_error.h), with the Cramer-Rao
// covariance s^2 [Re(X^H X)]^-1 of flightid/frequency/frequency_regression.h.
// Every state must be measured, or follow from fitted outputs whose equations
// are affine in the states and do not depend on the free parameters (e.g.
// w = (V^2 alpha + W0 u) / U0 of the NT-33A body-axis model from alpha and u):
// such a state is reconstructed from them by least squares, and the notes say so.
//
// Output error (method frequency_output_error). The model is linearized by
// autodiff at an operating point (zero for an affine model; else the trim
// nearest the data's mean flight condition, flightid/trim/operating_point.h)
// into its local affine form x' = c + A x + B u, y = e + C x + D u, whose
// blocks must be affine in the free parameters (checked at a second parameter
// point, like the linearity of equation error). Transformed exactly,
//   Y(w) = C (jwI - A)^-1 [B U(w) + c C1(w) + x(0) - x(T) e^{-jwT}] + D U(w) + e C1(w),
// C1 the transform of the constant 1: the initial state x(0) (given, first
// sample or estimated per maneuver, as fit: initial_state says) and the final
// state x(T) (estimated per maneuver) make the relation exact for maneuvers
// that do not start or end at trim. It is a transfer-function model with the
// inputs [u, 1, 1, e^{-jwT}] and is estimated by
// flightid/frequency/frequency_output_error.h: Levenberg-Marquardt with
// autodiff sensitivities for fixed R, R_i = (1/M) sum |v_i|^2 relaxed, the
// Cramer-Rao bounds from the Fisher information F = sum (2 / R_i) Re(dv^H dv).
//
// Zero-frequency parameters: a free parameter whose regressors are constant in
// time (equation error) or that enters only c and e (output error) -- a bias
// such as Z0, M0 -- acts through C1(w), which vanishes at multiples of 1/T. It
// is not estimated; it keeps its start value (a warning names it), as do
// output biases (fit: biases).
// clang-format on
#pragma once

#include <Eigen/Core>
#include <string>

#include "flightid/core/fit_options.h"
#include "flightid/core/fit_summary.h"
#include "flightid/core/parameter_set.h"
#include "flightid/frequency/fourier_transform.h"
#include "flightid/frequency/frequency_output_error.h"
#include "flightid/identify/experiment.h"

namespace flightid {

struct FrequencyEstimatorOptions {
  // The band (Hz), min < max; frequencies above zero only.
  double min_frequency_hz = 0.0;
  double max_frequency_hz = 0.0;
  // Spacing of the analysis frequencies (Hz); 0: each maneuver's resolution
  // 1/T (the frequencies are then multiples of it).
  double spacing_hz = 0.0;
  // kEuler or kTrapezoidal (the rules the real-time recursion of
  // flightid/identify/recursive_frequency_estimator.h can apply too) or kCubic.
  FourierRule rule = FourierRule::kTrapezoidal;
  // Frequency output error: the solver of each relaxation, the relaxations,
  // their tolerance (relative change of each R_i), and R fixed or estimated.
  // R is per sample (SI^2) for the scaled transforms above.
  FrequencyOutputErrorOptions output_error;
  // |correlation| above which a pair of estimates is warned about.
  double correlation_warning = 0.95;

  // The options of an experiment's fit: block: band, spacing, max_iterations,
  // convergence, noise (InputError naming the output when a fixed variance
  // is missing).
  static FrequencyEstimatorOptions From(const FitOptions& fit,
                                        const Experiment& experiment);
  bool IsValid(std::string* why) const;
};

// The analysis frequencies (rad/s) of one maneuver: 2 pi f for f = f0, f0 +
// df, ... (a given spacing) or the multiples of 1/T in [f0, f1] (none), f > 0.
// Throws InputError when f1 is at or above the Nyquist frequency of the
// maneuver or the band holds no frequency.
Eigen::VectorXd AnalysisFrequencies(const Segment& segment,
                                    const FrequencyEstimatorOptions& options);

// Both return a FitSummary of the model parameters (and, for output error, the
// estimated initial states), method set, termination and message filled,
// without time histories (the pipeline flies the estimates through the data,
// flightid/pipeline/fit_pipeline.h). Throw InputError for options the
// experiment cannot meet (a state that is neither measured nor reconstructible,
// a model not linear in its free parameters, too few frequencies).
FitSummary EstimateFrequencyDomainEquationError(
    const Experiment& experiment,
    const ParameterSet& start,
    const FrequencyEstimatorOptions& options);
FitSummary EstimateFrequencyDomainOutputError(
    const Experiment& experiment,
    const ParameterSet& start,
    const FrequencyEstimatorOptions& options);

}  // namespace flightid

// clang-format off
// Low-order equivalent systems (LOES): a transfer function with a time delay
// fitted to a frequency response (MIL-STD-1797A, the equivalent-system
// criteria; Hodgkinson, "Aircraft Handling Qualities", AIAA 1999; Tischler &
// Remple, "Aircraft and Rotorcraft System Identification", 2nd ed., AIAA 2012,
// ch. 12).
//
// The model (s = jw; numerator and denominator orders as options):
//   T(s) = K prod_i (s + z_i) e^{-tau s}
//          / [s^k prod_j (s^2 + 2 zeta_j wn_j s + wn_j^2) prod_l (s + p_l)],
// e.g. pitch rate to elevator, q/de = K (s + 1/T_theta2) e^{-tau s} /
// (s^2 + 2 zeta_sp wn_sp s + wn_sp^2): one first-order zero, one second-order
// pole pair. Magnitude in dB, phase in deg:
//   |T|_dB = 20 log10|K| + sum_i 10 log10(w^2 + z_i^2)
//            - sum_j 10 log10((wn_j^2 - w^2)^2 + (2 zeta_j wn_j w)^2)
//            - sum_l 10 log10(w^2 + p_l^2) - 20 k log10 w,
//   angle T = angle K + sum_i atan2(w, z_i) - sum_j atan2(2 zeta_j wn_j w, wn_j^2 - w^2)
//             - sum_l atan2(w, p_l) - 90 k - (180/pi) w tau     (deg; angle K = 0 or 180).
//
// The mismatch cost over the n frequencies of the band (MIL-STD-1797A; CIFER's
// NAVFIT), with the phase difference wrapped to (-180, 180]:
//   J = (20/n) sum_w W_gamma [W_g (|H|_dB - |T|_dB)^2 + W_p (angle H - angle T)^2],
//   W_g = 1 (per dB^2),  W_p = 0.01745 (per deg^2),  W_gamma = [1.58 (1 - e^{-gamma^2})]^2,
// minimized by Ceres (Levenberg-Marquardt, autodiff) on the residuals
// sqrt((20/n) W_gamma W_g) (|H|_dB - |T|_dB) and sqrt((20/n) W_gamma W_p)
// (angle H - angle T), so J = sum of the squared residuals. Guidance
// (Tischler & Remple ch. 12; MIL-STD-1797A): J <= 100 is a good match;
// larger J means the low-order form does not describe the response.
//
// Standard errors: from the Gauss-Newton Hessian with the residual variance,
//   Cov = s^2 (R^T R)^-1,  s^2 = J / (2n - p),  R the Jacobian of the residuals,
// i.e. the weights are taken as relative and their common scale is estimated
// from the fit (an insensitivity-style bound; the weights are not the inverse
// variances of the frequency-response errors, so this is an estimate of the
// scatter, not a Cramer-Rao bound).
// clang-format on
#pragma once

#include <ceres/ceres.h>

#include <Eigen/Core>
#include <string>
#include <vector>

namespace flightid {

// The structure of T(s) and the values of its parameters (start values in,
// estimates out).
struct EquivalentSystemParameters {
  double gain = 1.0;                                  // K (units of H)
  std::vector<double> zeros_rad_per_s;                // z_i (e.g. 1/T_theta2)
  std::vector<double> natural_frequencies_rad_per_s;  // wn_j
  std::vector<double> damping_ratios;                 // zeta_j
  std::vector<double> poles_rad_per_s;                // p_l (e.g. 1/T_r)
  int integrators = 0;                                // k (not estimated)
  double delay_s = 0.0;                               // tau

  int num_second_order() const {
    return static_cast<int>(natural_frequencies_rad_per_s.size());
  }
  // Same number of natural frequencies and damping ratios, all finite,
  // integrators >= 0.
  bool IsValid(std::string* why) const;
};

struct EquivalentSystemOptions {
  // Fit only the frequencies in [min, max] (rad/s); 0 and inf: all.
  double min_frequency_rad_per_s = 0.0;
  double max_frequency_rad_per_s = INFINITY;
  double gain_weight = 1.0;       // W_g, per dB^2
  double phase_weight = 0.01745;  // W_p, per deg^2
  // W_gamma = [1.58 (1 - e^{-gamma^2})]^2 when true, 1 when false.
  bool coherence_weighting = true;
  bool estimate_delay = true;  // false: tau stays at its start value
  // Defaults by the constructor: Levenberg-Marquardt, DENSE_QR, 200
  // iterations, silent.
  ceres::Solver::Options solver;

  EquivalentSystemOptions();
  bool IsValid(std::string* why) const;
};

struct EquivalentSystemSummary {
  EquivalentSystemParameters estimates;
  // The same layout holding the standard errors (integrators 0; a fixed delay
  // has standard error 0).
  EquivalentSystemParameters standard_errors;
  // [K, z_i..., (zeta_j, wn_j)..., p_l..., tau] in this order.
  std::vector<std::string> parameter_names;
  Eigen::MatrixXd covariance;
  double cost = 0.0;  // J
  int frequencies_used = 0;
  int iterations = 0;
  bool converged = false;
  std::string message;
  Eigen::VectorXd fitted_magnitude_db;  // |T|_dB at the frequencies used
  Eigen::VectorXd fitted_phase_deg;     // angle T (unwrapped) at those
  Eigen::VectorXd frequencies_used_rad_per_s;

  // J <= 100 (see above).
  bool IsGoodMatch() const { return cost <= 100.0; }
  bool IsSolutionUsable() const;
  std::string BriefReport() const;
  std::string FullReport() const;
};

// response: H at the frequencies (complex, e^{-jwt}); coherence: gamma^2 at the
// same frequencies (ignored without coherence weighting; may then be empty).
// Throws InputError for invalid options or start, sizes that disagree, or
// fewer frequencies in the band than half the parameters.
EquivalentSystemSummary FitEquivalentSystem(
    const Eigen::VectorXd& frequencies_rad_per_s,
    const Eigen::VectorXcd& response,
    const Eigen::VectorXd& coherence,
    const EquivalentSystemParameters& start,
    const EquivalentSystemOptions& options = EquivalentSystemOptions());

// |T|_dB and angle T (deg, continuous in w) of the model at one frequency.
void EquivalentSystemResponse(const EquivalentSystemParameters& parameters,
                              double frequency_rad_per_s,
                              double* magnitude_db,
                              double* phase_deg);

}  // namespace flightid

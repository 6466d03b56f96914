// clang-format off
// Real-time frequency-domain identification (Morelli, "Real-time parameter
// estimation in the frequency domain", J. Guidance, Control, and Dynamics
// 23(5), 2000; Klein & Morelli, AIAA 2006, ch. 7): the finite
// Fourier transforms at a fixed frequency set are updated sample by sample,
//   X_k(w) = X_{k-1}(w) + x_k e^{-j w k dt} dt,
//   e^{-j w k dt} = e^{-j w (k-1) dt} e^{-j w dt}    (the rotation precomputed),
// so each sample costs one complex rotation per frequency and one real-times-
// complex multiply-add per frequency and channel, independent of the record
// length. The phasors are recomputed from cos/sin every 1024 samples so the
// rounding of the repeated rotation does not accumulate.
//
// At any time the regression of flightid/frequency/frequency_regression.h is
// solved on the transforms so far: for state equation i,
//   Z_i = j w X_i + [x_i(t_k) e^{-j w t_k} - x_i(0)]   (end terms; the maneuver
//                                                     need not be at trim now),
//   theta_i = [Re(X^H X)]^-1 Re(X^H Z_i),   Cov = s^2 [Re(X^H X)]^-1,
// with X the transforms of the equation's regressors. With the trapezoidal
// rule the sums are corrected at solve time,
//   X - dt (x_0 + x_k e^{-j w t_k}) / 2,
// so the rule costs nothing per sample; the estimates equal those of the batch
// EstimateStateEquations with the same rule on the record so far.
// clang-format on
#pragma once

#include <Eigen/Core>
#include <complex>
#include <string>
#include <vector>

#include "flightid/frequency/fourier_transform.h"
#include "flightid/frequency/frequency_regression.h"

namespace flightid {

// Transforms of `channels` signals at fixed frequencies, updated per sample
// (Euler sums: dt sum_{i <= k} x_i e^{-j w i dt}, t_0 = 0 at the first
// sample).
class RecursiveFourierTransform {
 public:
  RecursiveFourierTransform(const Eigen::VectorXd& frequencies_rad_per_s,
                            double sample_period_s,
                            int channels);

  // Adds sample k (channels values).
  void Update(const double* sample);
  void Reset();

  // frequency x channel.
  const Eigen::MatrixXcd& transforms() const { return sums_; }
  // e^{-j w t_k} of the last sample added (1 before any).
  const Eigen::VectorXcd& last_phasors() const { return last_phasor_; }
  Eigen::Index samples() const { return samples_; }
  double sample_period_s() const { return dt_; }
  const Eigen::VectorXd& frequencies_rad_per_s() const { return w_; }
  int channels() const { return channels_; }

 private:
  Eigen::VectorXd w_;
  double dt_;
  int channels_;
  Eigen::VectorXcd rotation_;     // e^{-j w dt}
  Eigen::VectorXcd next_phasor_;  // e^{-j w t_{k+1}}
  Eigen::VectorXcd last_phasor_;  // e^{-j w t_k}
  Eigen::MatrixXcd sums_;         // dt sum x e^{-j w t}
  Eigen::Index samples_ = 0;
};

struct RealTimeFrequencyRegressionOptions {
  // The fixed frequency set (Morelli 2000 used about 0.1 to 1.5 Hz in steps
  // of 0.04 Hz for the short period).
  Eigen::VectorXd frequencies_rad_per_s;
  double sample_period_s = 0.0;
  int num_states = 0;
  int num_inputs = 0;
  // For each state equation the regressors as indices into [x_1..x_n,
  // u_1..u_m]; empty: every state and input for every equation.
  std::vector<std::vector<int>> regressors;
  // kEuler or kTrapezoidal.
  FourierRule rule = FourierRule::kTrapezoidal;
  bool end_terms = true;
  FrequencyRegressionOptions regression;

  bool IsValid(std::string* why) const;
};

class RealTimeFrequencyRegression {
 public:
  // Throws InputError when the options are invalid.
  explicit RealTimeFrequencyRegression(
      const RealTimeFrequencyRegressionOptions& options);

  // One sample of the states (num_states values) and inputs (num_inputs).
  void Update(const double* state, const double* input);
  void Reset();

  // The regression of state equation `equation` on the samples so far
  // (regressor names x_i / u_j). Throws InputError before there are enough
  // samples for the transforms to be defined (1).
  FrequencyRegressionSummary Solve(int equation) const;
  std::vector<FrequencyRegressionSummary> SolveAll() const;

  Eigen::Index samples() const { return transform_.samples(); }
  const RecursiveFourierTransform& transform() const { return transform_; }

 private:
  RealTimeFrequencyRegressionOptions options_;
  RecursiveFourierTransform transform_;
  Eigen::VectorXd first_, last_;  // [x; u] at the first and last sample
  std::vector<double> scratch_;
};

}  // namespace flightid

// clang-format off
// The finite Fourier transform of sampled signals at any chosen frequencies
// (Klein & Morelli, "Aircraft System Identification", AIAA 2006, ch. 7;
// the approach of Morelli's SIDPAC, which evaluates it by the chirp-z
// transform at an arbitrary uniform frequency grid instead of the FFT bins).
//
// Sign convention: e^{-j w t}, w in rad/s, time measured from the first
// sample, t_k = k dt, k = 0 .. N-1, T = (N - 1) dt.
//
//   X(w) = integral_0^T x(t) e^{-j w t} dt              (finite Fourier integral)
//
// approximated by one of three rules (theta = w dt, S(w) = sum_k x_k e^{-j theta k}):
//
//   kEuler        X = dt S(w)
//                 the rectangle rule of Klein & Morelli's discrete approximation;
//                 it is the sum the real-time recursion updates
//                 (flightid/frequency/recursive_fourier.h).
//   kTrapezoidal  X = dt [S(w) - x_0 / 2 - x_{N-1} e^{-j theta (N-1)} / 2]
//                 the end points at half weight. By the Euler-Maclaurin formula
//                 (f = x e^{-j w t}):
//                   X_trap - X = dt^2/12 [f'(T) - f'(0)] - dt^4/720 [f'''(T) - f'''(0)] + O(dt^6)
//                 and X_Euler - X = dt/2 [f(0) + f(T)] + (X_trap - X).
//   kCubic        the end-corrected rule of Press, Teukolsky, Vetterling &
//                 Flannery, "Numerical Recipes", 3rd ed., sec. 13.9 (cubic
//                 interpolation of x, the exponential integrated exactly):
//                   X = dt {W(theta) S(w) + sum_{i=0..3} conj(a_i(theta)) x_i
//                          + e^{-j theta (N-1)} sum_{i=0..3} a_i(theta) x_{N-1-i}}
//                 with Numerical Recipes' W and a_i (written there for e^{+j w t},
//                 hence the conjugates here). The error is that of piecewise
//                 cubic interpolation of x alone, independent of w up to the
//                 Nyquist frequency:
//                   |X_cubic - X| <= (1/24) dt^4 T max|x''''|.
//
// Evaluation: S(w) for an arbitrary frequency vector by the direct recursion
// (the phasor e^{-j theta k} advanced by one complex rotation per sample,
// re-anchored with cos/sin every 1024 samples so rounding does not accumulate)
// or, for a uniform grid w_m = w_0 + m dw, by the chirp-z transform (Rabiner,
// Schafer & Rader, 1969; Bluestein's identity m k = (m^2 + k^2 - (m - k)^2)/2
// turns the sum into one convolution of length >= N + M - 1, done with FFTs).
// Both give the same S to rounding.
// clang-format on
#pragma once

#include <Eigen/Core>
#include <string>

namespace flightid {

// What is removed from each channel before it is transformed.
enum class Detrend {
  kNone,  // the samples as they are
  kMean,  // x_k - mean(x)
  kLine,  // x_k - (a + b t_k), the least-squares line
};
std::string ToString(Detrend detrend);
// false when `name` is none of none, mean, line.
bool DetrendFromString(const std::string& name, Detrend* detrend);

enum class FourierRule { kEuler, kTrapezoidal, kCubic };
std::string ToString(FourierRule rule);
bool FourierRuleFromString(const std::string& name, FourierRule* rule);

enum class FourierEvaluation {
  kAuto,       // chirp-z for a uniform grid where it is cheaper, else recursion
  kRecursion,  // one rotation per sample and frequency: O(N M)
  kChirpZ,     // uniform grids only: O((N + M) log(N + M)) per channel
};
std::string ToString(FourierEvaluation evaluation);

// A uniform frequency grid: min, min + spacing, ... up to max (max included
// when it falls on the grid within 1e-9 of the spacing).
struct FrequencyBand {
  double min_frequency_rad_per_s = 0.0;
  double max_frequency_rad_per_s = 0.0;
  double spacing_rad_per_s = 0.0;

  // 0 <= min <= max, spacing > 0, and at most 10^6 frequencies.
  bool IsValid(std::string* why) const;
  Eigen::VectorXd Frequencies() const;
  // The grid whose spacing is the resolution of a record of `duration_s`:
  // dw = 2 pi / duration (Klein & Morelli recommend no finer spacing, since
  // the transforms at closer frequencies are correlated).
  static FrequencyBand WithRecordResolution(double min_frequency_rad_per_s,
                                            double max_frequency_rad_per_s,
                                            double duration_s);
};

struct FourierTransformOptions {
  // Applied to each channel over the whole record before the transform.
  Detrend detrend = Detrend::kNone;
  // kCubic needs at least 4 samples.
  FourierRule rule = FourierRule::kEuler;
  FourierEvaluation evaluation = FourierEvaluation::kAuto;

  bool IsValid(std::string* why) const;
};

// The transforms of the columns of `samples` (N samples x channels), sampled
// every `sample_period_s`: result(m, c) = X_c(frequencies_rad_per_s[m]), in
// units of the channel times seconds. Throws InputError for invalid options,
// a non-positive sample period, too few samples for the rule, non-finite
// samples, or kChirpZ with a non-uniform grid.
Eigen::MatrixXcd FiniteFourierTransform(
    const Eigen::MatrixXd& samples,
    double sample_period_s,
    const Eigen::VectorXd& frequencies_rad_per_s,
    const FourierTransformOptions& options = FourierTransformOptions());

// The samples with the mean or the least-squares line of each column removed.
Eigen::MatrixXd Detrended(const Eigen::MatrixXd& samples, Detrend detrend);

// The plain sums S_c(theta_m) = sum_k x_{k,c} e^{-j theta_m k} (theta in rad
// per sample), by the recursion.
Eigen::MatrixXcd DirectFourierSums(const Eigen::MatrixXd& samples,
                                   const Eigen::VectorXd& theta_rad);

// The same sums on the uniform grid theta_m = first + m step, m = 0 .. count-1,
// by the chirp-z transform.
Eigen::MatrixXcd ChirpZFourierSums(const Eigen::MatrixXd& samples,
                                   double first_theta_rad,
                                   double step_theta_rad,
                                   Eigen::Index count);

// True when frequencies[m] = frequencies[0] + m step within 1e-9 of the
// largest |frequency| (and of the spacing); the step is returned.
bool IsUniformGrid(const Eigen::VectorXd& frequencies, double* step);

}  // namespace flightid

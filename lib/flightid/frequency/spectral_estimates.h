// clang-format off
// Non-parametric frequency responses from averaged, windowed, overlapped
// segments (Welch's method; Bendat & Piersol, "Random Data", 4th ed., Wiley
// 2010, ch. 7, 9 and 11; Tischler & Remple, "Aircraft and Rotorcraft System
// Identification", 2nd ed., AIAA 2012, ch. 7-9, the CIFER method).
//
// Conventions: e^{-jwt}; frequencies w in rad/s (0 < w < pi / dt); spectra
// one-sided, per Hz; the cross-spectrum G_xy = (2/T) E[X^* Y]; phase in deg
// where the name says so, else rad.
//
// Segments: K segments of L = round(window_length_s / dt) samples, each
// shifted by S = round((1 - overlap_fraction) L) samples, the mean (or line)
// removed and multiplied by the window w_k; X_i(w) = dt sum_k w_k x_k
// e^{-j w k dt} (the Euler rule of flightid/frequency/fourier_transform.h at
// the requested frequencies, not only the FFT bins). Then
//   G_ab(w) = 2 / (K dt sum_k w_k^2) sum_i X_a,i(w)^* X_b,i(w)
// (the window's power sum_k w_k^2 makes the level that of the unwindowed
// signal: white noise of variance s^2 has G = 2 s^2 dt).
//
// Single input (Bendat & Piersol sec. 9.1-9.2):
//   H = G_xy / G_xx,    gamma^2 = |G_xy|^2 / (G_xx G_yy),
//   eps(|H|) = sqrt(1 - gamma^2) / (|gamma| sqrt(2 n)),   sd(angle H) = eps rad,
// (normalized random errors, Bendat & Piersol ch. 9), n the effective
// number of averages. With overlapped windows the segments are not
// independent; n is Welch's (1967) equivalent count for white Gaussian data,
//   1/n = (1/K) [1 + 2 sum_{j=1}^{K-1} (1 - j/K) rho(j)],
//   rho(j) = (sum_k w_k w_{k+jS})^2 / (sum_k w_k^2)^2,
// (Hann with 50 % overlap: rho(1) = 0.167^2 ... n ~ 0.95 K for large K).
//
// Several inputs, correlated (Bendat & Piersol ch. 7; Tischler & Remple ch. 9,
// conditioned MISO): with the input spectral matrix G_xx (q x q, element
// (a, b) = G_{x_a x_b}) and the input-output vector G_xy,
//   H = G_xx^-1 G_xy                      (least squares of Y = sum_a H_a X_a),
//   multiple coherence   gamma^2_{y:x} = G_xy^H G_xx^-1 G_xy / G_yy,
//   partial coherence of input a with the others r removed (Schur complements):
//     G_aa.r = G_aa - G_ar G_rr^-1 G_ra,   G_ay.r = G_ay - G_ar G_rr^-1 G_ry,
//     G_yy.r = G_yy - G_yr G_rr^-1 G_ry,   gamma^2_{ay.r} = |G_ay.r|^2 / (G_aa.r G_yy.r),
//   eps(|H_a|) = sqrt(1 - gamma^2_{ay.r}) / (|gamma_{ay.r}| sqrt(2 (n - q + 1))),
// the single-input formula with the partial coherence (the residual noise
// spectrum over the conditioned input spectrum: Var H_a = G_nn / (n G_aa.r),
// G_nn = (1 - gamma^2_{ay.r}) G_yy.r) and q - 1 degrees of freedom spent on
// the conditioning.
//
// Confidence region (Goodman 1965; Bendat & Piersol ch. 9): for Gaussian
// noise, given the inputs, S_xx |H_hat - H|^2 and the residual sum of n
// averages are sigma^2/2 chi^2_2 and sigma^2/2 chi^2_{2(n-q)}, independent, so
//   |H_hat - H|^2 / |H_hat|^2 <= F_{2, 2(n-q); p} (1 - gamma^2) / ((n - q) gamma^2)
// with probability p: a circle about H_hat in the complex plane, exact for
// independent segments (for large n the radius tends to eps sqrt(chi^2_2;p),
// 2.45 eps at 95 %; with n = 3 averages it is 1.9 times that). F(2, v) has the
// closed-form quantile F_p = (v/2) [(1 - p)^(-2/v) - 1]. q = 1 for a single
// input; conditioned on q - 1 others, the partial coherence.
//
// Composite of several window lengths (Tischler & Remple ch. 8, CIFER's
// COMPOSITE, here in closed form): at each frequency the windows' spectra
// G_xx, G_yy, G_xy are averaged with weights 1 / eps_k^2 (eps_k the random
// error of |H| of window k); H and gamma^2 follow from the averaged spectra.
// Short windows (more averages) dominate at high frequency, long windows
// (resolution) at low frequency, where their coherence is higher. The
// composite is H_c = sum_k a_k H_k with a_k = w_k G_xx,k / sum_j w_j G_xx,j;
// the windows use the same data, so their errors correlate (by at most 1),
// and |H_c - H| <= sum_k a_k |H_k - H|: the composite's random error and
// confidence radius are taken as sum_k a_k eps_k |H_k| / |H_c| and the same
// of the radii (the bound for fully correlated windows; treating them as
// independent, 1 / sum 1/eps_k^2, would claim too much).
//
// Bias: a windowed segment is not the system's response to the windowed
// input alone (the response to the input before the segment leaks in, and
// the window smooths H over its resolution bandwidth, 1.5 / T_w Hz for Hann;
// Bendat & Piersol ch. 8 and 9), so H_hat is biased, and for short
// records (few averages) the bias can exceed the random error: on the
// bundled 40 s elevator multisine (nt33a-longitudinal-frequency, windows 20,
// 10 and 5 s) it reaches 2.2 dB in |q/de| at 0.05-0.3 Hz, where the circle's
// radius is 3-20 % (measured by the pipeline, which prints it). Using a
// window only above two of its cycles made it larger there (2.8 dB), so all
// windows take part everywhere, weighted as above. The bias is
// the same for any output passed through the same segments, windows and
// weights: H_hat is linear in the output for given inputs (sum_i X_i^* Y_i /
// sum_i |X_i|^2). A reference output (e.g. an identified model's simulated
// outputs) passed alongside is therefore estimated with the data's own bias,
// and H_hat - H_hat_ref is the estimate of the response from the inputs to
// the residual y - y_ref alone, to which the confidence region above applies.
// clang-format on
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "flightid/frequency/fourier_transform.h"

namespace flightid {

enum class SpectralWindow { kRectangular, kHann, kTukey };
std::string ToString(SpectralWindow window);

struct SpectralOptions {
  // Segment length (s); shorter segments average more, longer ones resolve
  // lower frequencies (resolution 2 pi / window_length_s rad/s).
  double window_length_s = 10.0;
  // Overlap of consecutive segments, [0, 0.95]; 0.5 for Hann (Welch), CIFER
  // uses up to 0.8.
  double overlap_fraction = 0.5;
  SpectralWindow window = SpectralWindow::kHann;
  // kTukey: the fraction of the window (both ends together) that is
  // cosine-tapered, (0, 1]; 1 is the Hann window.
  double tukey_taper_fraction = 0.5;
  // Removed from every segment before windowing.
  Detrend detrend = Detrend::kMean;

  bool IsValid(std::string* why) const;
};

// The window samples w_0 .. w_{L-1}.
Eigen::VectorXd WindowSamples(const SpectralOptions& options, Eigen::Index L);

// Welch's equivalent number of independent averages (above).
double EffectiveAverages(const Eigen::VectorXd& window,
                         Eigen::Index shift,
                         Eigen::Index segments);

struct SpectralEstimate {
  Eigen::VectorXd frequencies_rad_per_s;
  Eigen::VectorXd input_autospectrum;   // G_xx, (input unit)^2 / Hz
  Eigen::VectorXd output_autospectrum;  // G_yy, (output unit)^2 / Hz
  Eigen::VectorXcd cross_spectrum;      // G_xy
  Eigen::VectorXcd frequency_response;  // H = G_xy / G_xx
  Eigen::VectorXd coherence;            // gamma^2
  // eps(|H|), a fraction of |H|; the random error of the phase is the same
  // number in rad.
  Eigen::VectorXd magnitude_random_error;
  Eigen::VectorXd phase_random_error_deg;
  // The radius of the 95 % confidence circle of H (above), a fraction of |H|.
  Eigen::VectorXd confidence_radius;
  // With a reference output: its cross-spectrum G_{x y_ref} and its response
  // G_{x y_ref} / G_xx through the same segments and weights (else empty).
  Eigen::VectorXcd reference_cross_spectrum;
  Eigen::VectorXcd reference_response;
  // The window lengths combined (one for a single window), segments and
  // effective averages of each.
  std::vector<double> window_lengths_s;
  std::vector<int> segments;
  std::vector<double> effective_averages;

  // 20 log10 |H| and the phase in deg, unwrapped along frequency.
  Eigen::VectorXd MagnitudeDb() const;
  Eigen::VectorXd PhaseDeg() const;
};

struct ConditionedSpectralEstimate {
  Eigen::VectorXd frequencies_rad_per_s;
  // Per frequency the q x q input spectral matrix G_xx.
  std::vector<Eigen::MatrixXcd> input_spectral_matrix;
  Eigen::MatrixXcd input_output_cross_spectrum;  // frequency x input, G_{x_a y}
  Eigen::VectorXd output_autospectrum;           // G_yy
  Eigen::MatrixXcd frequency_response;           // frequency x input, H_a
  Eigen::VectorXd multiple_coherence;            // gamma^2_{y:x}
  Eigen::MatrixXd partial_coherence;             // frequency x input
  // frequency x input: G_aa.r, input a's autospectrum conditioned on the
  // others (its part the other inputs do not explain).
  Eigen::MatrixXd conditioned_input_autospectrum;
  Eigen::MatrixXd ordinary_coherence;      // frequency x input
  Eigen::MatrixXd magnitude_random_error;  // frequency x input, eps(|H_a|)
  Eigen::MatrixXd phase_random_error_deg;  // frequency x input
  Eigen::MatrixXd confidence_radius;       // frequency x input, 95 %
  // With a reference output: G_xx^-1 G_{x y_ref} (frequency x input).
  Eigen::MatrixXcd reference_response;
  int segments = 0;
  double effective_averages = 0.0;
};

// The level-p confidence radius of H as a fraction of |H_hat| (above), from
// the (partial) coherence, the averages n and the inputs q; infinite when n <=
// q or gamma^2 = 0.
double ConfidenceRadius(double coherence,
                        double averages,
                        int inputs,
                        double level = 0.95);

// Single input, single output; `reference_output` (may be null), of the
// output's length, is estimated alongside (above). Throws InputError for
// invalid options, samples of different lengths, a record shorter than one
// window, or frequencies outside (0, pi / dt).
SpectralEstimate EstimateFrequencyResponse(
    const Eigen::VectorXd& input,
    const Eigen::VectorXd& output,
    double sample_period_s,
    const Eigen::VectorXd& frequencies_rad_per_s,
    const SpectralOptions& options = SpectralOptions(),
    const Eigen::VectorXd* reference_output = nullptr);

// The composite of the windows (same frequencies; see above). Throws
// InputError when they are empty or their frequencies differ.
SpectralEstimate CompositeFrequencyResponse(
    const std::vector<SpectralEstimate>& windows);

// EstimateFrequencyResponse for each window length (options otherwise as
// given), then their composite.
SpectralEstimate EstimateCompositeFrequencyResponse(
    const Eigen::VectorXd& input,
    const Eigen::VectorXd& output,
    double sample_period_s,
    const Eigen::VectorXd& frequencies_rad_per_s,
    const std::vector<double>& window_lengths_s,
    const SpectralOptions& options = SpectralOptions(),
    const Eigen::VectorXd* reference_output = nullptr);

// Several (correlated) inputs, one output: inputs is samples x q.
ConditionedSpectralEstimate EstimateConditionedFrequencyResponses(
    const Eigen::MatrixXd& inputs,
    const Eigen::VectorXd& output,
    double sample_period_s,
    const Eigen::VectorXd& frequencies_rad_per_s,
    const SpectralOptions& options = SpectralOptions(),
    const Eigen::VectorXd* reference_output = nullptr);

// A run of consecutive frequencies whose coherence is below the threshold.
struct LowCoherenceBand {
  double min_frequency_rad_per_s = 0.0;
  double max_frequency_rad_per_s = 0.0;
  double min_coherence = 0.0;  // the lowest gamma^2 in the run
};

// The runs with gamma^2 < threshold (0.6 by default: Tischler & Remple's
// guideline for an acceptable frequency response), for a warning.
std::vector<LowCoherenceBand> LowCoherenceBands(
    const Eigen::VectorXd& frequencies_rad_per_s,
    const Eigen::VectorXd& coherence,
    double threshold = 0.6);

}  // namespace flightid

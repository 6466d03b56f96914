#include "flightid/frequency/spectral_estimates.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <random>

#include "flightid/core/error.h"
#include "flightid/frequency/transfer_function.h"
#include "synthetic.h"
#include "test_util.h"

namespace flightid {
namespace {

// Two inputs into one output: y = H1 x1 + H2 x2 + n with H1 = q/elevator of
// the short period and H2 = 2 / (s + 2), x2 = 0.6 x1 + 0.8 e (correlated:
// input coherence 0.36).
//   states alpha, q, z:  z' = -2 z + 2 x2,  y = q + z.
struct TwoInputFlight {
  static constexpr double kDt = 0.02;
  static constexpr double kDuration = 300.0;
  StateSpaceModel model;
  Eigen::MatrixXd inputs;
  Eigen::VectorXd output;
  Eigen::VectorXd w;
  TwoInputFlight() {
    const Eigen::VectorXd t = testing::ShortPeriodTruth();
    model.A.resize(3, 3);
    model.A << t[0], t[1], 0, t[2], t[3], 0, 0, 0, -2.0;
    model.B.resize(3, 2);
    model.B << t[4], 0, t[5], 0, 0, 2.0;
    model.C.resize(1, 3);
    model.C << 0, 1, 1;
    model.D = Eigen::MatrixXd::Zero(1, 2);
    model.states = {{"alpha", "rad"}, {"q", "rad/s"}, {"z", "rad/s"}};
    model.inputs = {{"x1", "rad"}, {"x2", "rad"}};
    model.outputs = {{"y", "rad/s"}};
    const int substeps = 4;
    const double h = kDt / substeps;
    const testing::RandomMultisine x1(testing::Seed(), 0.02, h / 2,
                                      kDuration + 1);
    const testing::RandomMultisine e(testing::Seed() + 7, 0.02, h / 2,
                                     kDuration + 1);
    const Eigen::Index n = static_cast<Eigen::Index>(kDuration / kDt) + 1;
    const testing::SimulatedRecord r = testing::SimulateRk4(
        model,
        [&](double time) {
          Eigen::VectorXd u(2);
          u << x1(time), 0.6 * x1(time) + 0.8 * e(time);
          return u;
        },
        kDt, n, substeps);
    inputs = r.inputs;
    output = r.outputs.col(0) +
             testing::WhiteNoise(n, Eigen::VectorXd::Constant(1, 0.03),
                                 testing::Seed() + 11)
                 .col(0);
    FrequencyBand band;
    band.min_frequency_rad_per_s = 0.6;
    band.max_frequency_rad_per_s = 12.0;
    band.spacing_rad_per_s = 2 * M_PI / 20.0;
    w = band.Frequencies();
  }
  Eigen::VectorXcd Truth(int input) const {
    Eigen::VectorXcd H(w.size());
    for (Eigen::Index m = 0; m < w.size(); ++m)
      H[m] = FrequencyResponse(model, w[m])(0, input);
    return H;
  }
};

// z = |H_hat - H|^2 / (eps^2 |H_hat|^2), eps the reported random error. For
// Gaussian output noise and given inputs (Bendat & Piersol ch. 9; Goodman's
// distribution), S_xx |H_hat - H|^2 and the residual sum of n averages are
// sigma^2/2 chi^2_2 and sigma^2/2 chi^2_{2(n-1)}, independent, and
// (1 - gamma^2)/gamma^2 = RSS / (|H_hat|^2 S_xx), so
//   z = 2 n / (n - 1) F(2, 2(n - 1))
// exactly; conditioned on q - 1 other inputs the same holds with n - q + 1
// and the partial coherence. F(2, v) has the closed-form quantile
//   F_p = (v/2) [(1 - p)^(-2/v) - 1].
// n here is Welch's equivalent count (the segments overlap), an approximation.
double NormalizedError(std::complex<double> estimate,
                       std::complex<double> truth,
                       double eps) {
  return std::norm(estimate - truth) / (eps * eps * std::norm(estimate));
}

double NormalizedErrorQuantile(double n, double p) {
  const double v = 2.0 * (n - 1.0);
  return 2.0 * n / (n - 1.0) * 0.5 * v * (std::pow(1.0 - p, -2.0 / v) - 1.0);
}

// The conditioned (MISO) estimate against the true H1, H2 with the partial-
// coherence bands (z above): of the 2 x 37 values at most 10 outside the
// 95 % band (3.7 expected; 11 or more has binomial probability 0.1 %), none
// outside the 99.99 % band. Output noise 0.03 rad/s: multiple coherence
// about 0.65 .. 0.98.
// The single-input estimate G_{x1 y} / G_{x1 x1} carries H2 G_{x1 x2} /
// G_{x1 x1} and misses its own band at most frequencies: the test would fail
// on an estimator that did not condition.
TEST(SpectralEstimates,
     ConditionedEstimateMatchesTheTrueResponsesWithinItsBands) {
  const TwoInputFlight f;
  SpectralOptions o;
  o.window_length_s = 20.0;
  const ConditionedSpectralEstimate e =
      EstimateConditionedFrequencyResponses(f.inputs, f.output, f.kDt, f.w, o);
  std::printf("  %d segments, %.1f effective averages\n", e.segments,
              e.effective_averages);
  const double dof = e.effective_averages - 1.0;  // n - q + 1, q = 2
  const double z95 = NormalizedErrorQuantile(dof, 0.95),
               z9999 = NormalizedErrorQuantile(dof, 0.9999);
  std::printf("  bands: z < %.2f (95 %%), %.2f (99.99 %%)\n", z95, z9999);
  int outside95 = 0, outside9999 = 0, total = 0;
  double worst = 0;
  for (int i = 0; i < 2; ++i) {
    const Eigen::VectorXcd H = f.Truth(i);
    for (Eigen::Index m = 0; m < f.w.size(); ++m) {
      const double z = NormalizedError(e.frequency_response(m, i), H[m],
                                       e.magnitude_random_error(m, i));
      outside95 += z > z95;
      outside9999 += z > z9999;
      worst = std::max(worst, z);
      ++total;
    }
  }
  std::printf(
      "  conditioned: %d of %d outside the 95 %% band, worst z %.2f; "
      "multiple coherence %.3f .. %.3f\n",
      outside95, total, worst, e.multiple_coherence.minCoeff(),
      e.multiple_coherence.maxCoeff());
  EXPECT_LE(outside95, 10);
  EXPECT_EQ(outside9999, 0);
  // Partial <= multiple coherence, both in [0, 1].
  for (Eigen::Index m = 0; m < f.w.size(); ++m) {
    EXPECT_LE(e.multiple_coherence[m], 1.0 + 1e-12);
    for (int i = 0; i < 2; ++i) {
      EXPECT_GE(e.partial_coherence(m, i), 0.0);
      EXPECT_LE(e.partial_coherence(m, i), e.multiple_coherence[m] + 1e-12);
    }
  }

  const SpectralEstimate siso =
      EstimateFrequencyResponse(f.inputs.col(0), f.output, f.kDt, f.w, o);
  const Eigen::VectorXcd H1 = f.Truth(0);
  int siso_outside = 0;
  for (Eigen::Index m = 0; m < f.w.size(); ++m)
    siso_outside += NormalizedError(siso.frequency_response[m], H1[m],
                                    siso.magnitude_random_error[m]) >
                    NormalizedErrorQuantile(siso.effective_averages[0], 0.95);
  std::printf("  single-input H1: %d of %d outside its 95 %% band\n",
              siso_outside, static_cast<int>(f.w.size()));
  EXPECT_GE(siso_outside, f.w.size() / 2);
}

// White noise of variance s^2: G = 2 s^2 dt at every frequency, and the
// estimates scatter over frequency with relative deviation 1/sqrt(n), n
// Welch's equivalent averages. Every second bin of the 10 s window, 240 of
// them (Hann estimates two bins apart correlate by (1/6)^2, nearly
// independent): the mean level within 3 % (5 of its deviations
// 1/sqrt(240 n) = 0.6 %), the scatter's ratio to 1/sqrt(n) within 0.85 ..
// 1.15 (its own deviation about 1/sqrt(2 x 240) = 4.6 %).
TEST(SpectralEstimates, WhiteNoiseLevelAndWelchAverages) {
  const double dt = 0.01, s = 0.3;
  const Eigen::Index n = 60000;
  const Eigen::MatrixXd x =
      testing::WhiteNoise(n, Eigen::VectorXd::Constant(2, s), testing::Seed());
  SpectralOptions o;
  o.window_length_s = 10.0;
  FrequencyBand band;
  band.spacing_rad_per_s = 2 * 2 * M_PI / o.window_length_s;
  band.min_frequency_rad_per_s = band.spacing_rad_per_s;
  band.max_frequency_rad_per_s = 240 * band.spacing_rad_per_s;
  const SpectralEstimate e =
      EstimateFrequencyResponse(x.col(0), x.col(1), dt, band.Frequencies(), o);
  const Eigen::VectorXd level = e.input_autospectrum / (2 * s * s * dt);
  const double mean = level.mean();
  const double deviation =
      std::sqrt((level.array() - mean).square().sum() / (level.size() - 1));
  const double expected = 1.0 / std::sqrt(e.effective_averages[0]);
  std::printf(
      "  %d segments, %.2f effective; level %.4f, scatter %.4f vs %.4f\n",
      e.segments[0], e.effective_averages[0], mean, deviation, expected);
  EXPECT_NEAR(mean, 1.0, 0.03);
  EXPECT_GT(deviation / expected, 0.85);
  EXPECT_LT(deviation / expected, 1.15);
  // Welch's count for Hann at 50 %: rho(1) = (sum w_k w_{k+L/2})^2 / (sum
  // w^2)^2 = (1/6)^2 for large L, so 1/n ~ (1/K)(1 + 2 / 36).
  const double K = e.segments[0];
  EXPECT_NEAR(e.effective_averages[0], K / (1.0 + 2.0 / 36.0 * (1 - 1 / K)),
              0.02 * K);
}

// The composite of 10, 20 and 40 s windows on a single-input flight (q of
// the short period, output noise 0.01 rad/s): within its 95 % confidence
// circles against the true response (the composite's radius is the bound for
// fully correlated windows, at least as wide as the exact circle: at most 7
// of 37 outside, binomial probability of 8 or more 0.1 %), and its eps at
// least the smallest of the windows' (eps_c = sum a_k eps_k |H_k| / |H_c|
// with a_k >= 0, sum a_k = 1 and sum a_k |H_k| >= |H_c|).
TEST(SpectralEstimates, CompositeOfThreeWindows) {
  const double dt = 0.02, duration = 300.0;
  const int substeps = 4;
  const StateSpaceModel model =
      testing::ShortPeriod(testing::ShortPeriodTruth());
  const testing::RandomMultisine x(testing::Seed() + 3, 0.02, dt / substeps / 2,
                                   duration + 1);
  const Eigen::Index n = static_cast<Eigen::Index>(duration / dt) + 1;
  const testing::SimulatedRecord r = testing::SimulateRk4(
      model, [&](double t) { return Eigen::VectorXd::Constant(1, x(t)); }, dt,
      n, substeps);
  const Eigen::VectorXd y =
      r.outputs.col(1) + testing::WhiteNoise(n,
                                             Eigen::VectorXd::Constant(1, 0.01),
                                             testing::Seed() + 5)
                             .col(0);
  FrequencyBand band;
  band.min_frequency_rad_per_s = 0.6;
  band.max_frequency_rad_per_s = 12.0;
  band.spacing_rad_per_s = 2 * M_PI / 20.0;
  const Eigen::VectorXd w = band.Frequencies();
  const std::vector<double> lengths = {10.0, 20.0, 40.0};
  const SpectralEstimate composite =
      EstimateCompositeFrequencyResponse(r.inputs.col(0), y, dt, w, lengths);
  ASSERT_EQ(composite.window_lengths_s.size(), 3u);
  std::vector<SpectralEstimate> windows;
  for (double length : lengths) {
    SpectralOptions o;
    o.window_length_s = length;
    windows.push_back(EstimateFrequencyResponse(r.inputs.col(0), y, dt, w, o));
  }
  int outside = 0;
  for (Eigen::Index m = 0; m < w.size(); ++m) {
    double best = INFINITY;
    for (const auto& e : windows)
      best = std::min(best, e.magnitude_random_error[m]);
    EXPECT_GE(composite.magnitude_random_error[m], best * (1 - 1e-12));
    const std::complex<double> truth = FrequencyResponse(model, w[m])(1, 0);
    const std::complex<double> h = composite.frequency_response[m];
    outside +=
        std::abs(h - truth) > composite.confidence_radius[m] * std::abs(h);
  }
  std::printf("  composite: %d of %d outside the 95 %% band\n", outside,
              static_cast<int>(w.size()));
  EXPECT_LE(outside, 7);
}

// The 95 % confidence circle on a record as short as the bundled flights'
// (40 s, windows of 20, 10 and 5 s: 3 to 15 averages), over 150 independent
// flights (random-phase multisines, output noise 0.04 rad/s on q of the
// short period: coherence 0.24 to 0.99; with less noise the leakage, which
// the coherence counts as noise, widens the circle and it holds more than
// 95 %), at 0.5, 1.0, 1.5 and 2.0 Hz
// (four frequencies 0.5 Hz apart: more than two resolution bandwidths of the
// shortest window, so the estimates at them are nearly independent): 600
// trials of "is the truth inside?".
//
// Against the noise-free output passed through the same segments as a
// reference (the estimator's bias cancels; flightid/frequency/
// spectral_estimates.h), a single window without overlap (independent
// segments: the circle is exact, Goodman's F distribution) holds the truth
// in Bin(600, 0.95) trials: mean 570, sd 5.3; accepted within 3 sd, 554 to
// 586 (a check that fails with probability 0.3 % for a correct circle). With
// 50 % overlap n is Welch's equivalent count, an approximation: the same
// tolerance from below (at least 554); from above it is not asserted: the
// coherence counts the leakage as noise, which widens the circle a little,
// and with the approximate n (measured over five seeds: 574 to 586 of 600)
// the upper end would be a coin toss. The composite's radius is a bound
// (fully correlated windows): at least 554, the lower end. Against the true
// G(jw) instead of the reference, the 5 s window's bias shows: printed, not
// asserted.
TEST(SpectralEstimates, ConfidenceCircleHoldsItsLevelOnShortRecords) {
  const double dt = 0.02, duration = 40.0;
  const int substeps = 4, flights = 150;
  const StateSpaceModel model =
      testing::ShortPeriod(testing::ShortPeriodTruth());
  Eigen::VectorXd w(4);
  w << 2 * M_PI * 0.5, 2 * M_PI * 1.0, 2 * M_PI * 1.5, 2 * M_PI * 2.0;
  Eigen::VectorXcd truth(w.size());
  for (Eigen::Index m = 0; m < w.size(); ++m)
    truth[m] = FrequencyResponse(model, w[m])(1, 0);
  const Eigen::Index n = static_cast<Eigen::Index>(duration / dt) + 1;
  SpectralOptions independent;
  independent.window_length_s = 10.0;
  independent.overlap_fraction = 0.0;
  SpectralOptions overlapped;
  overlapped.window_length_s = 10.0;
  int inside_independent = 0, inside_overlapped = 0, inside_composite = 0;
  int inside_truth = 0, trials = 0;
  double coherence_lo = 1, coherence_hi = 0;
  for (int f = 0; f < flights; ++f) {
    const testing::RandomMultisine x(testing::Seed() + 100 + f, 0.02,
                                     dt / substeps / 2, duration + 1);
    const testing::SimulatedRecord r = testing::SimulateRk4(
        model, [&](double t) { return Eigen::VectorXd::Constant(1, x(t)); }, dt,
        n, substeps);
    const Eigen::VectorXd clean = r.outputs.col(1);
    const Eigen::VectorXd y =
        clean + testing::WhiteNoise(n, Eigen::VectorXd::Constant(1, 0.04),
                                    testing::Seed() + 1000 + f)
                    .col(0);
    const Eigen::VectorXd u = r.inputs.col(0);
    auto inside = [&](const SpectralEstimate& e, Eigen::Index m,
                      std::complex<double> centre) {
      const std::complex<double> h = e.frequency_response[m];
      return std::abs(h - centre) <= e.confidence_radius[m] * std::abs(h);
    };
    const SpectralEstimate a =
        EstimateFrequencyResponse(u, y, dt, w, independent, &clean);
    const SpectralEstimate b =
        EstimateFrequencyResponse(u, y, dt, w, overlapped, &clean);
    const SpectralEstimate c = EstimateCompositeFrequencyResponse(
        u, y, dt, w, {20.0, 10.0, 5.0}, SpectralOptions(), &clean);
    for (Eigen::Index m = 0; m < w.size(); ++m) {
      inside_independent += inside(a, m, a.reference_response[m]);
      inside_overlapped += inside(b, m, b.reference_response[m]);
      inside_composite += inside(c, m, c.reference_response[m]);
      inside_truth += inside(c, m, truth[m]);
      coherence_lo = std::min(coherence_lo, c.coherence[m]);
      coherence_hi = std::max(coherence_hi, c.coherence[m]);
      ++trials;
    }
  }
  std::printf(
      "  %d trials, coherence %.2f .. %.2f; inside the 95 %% circle: "
      "independent segments %d, 50 %% overlap %d, composite %d (about the "
      "truth instead of the reference: %d)\n",
      trials, coherence_lo, coherence_hi, inside_independent, inside_overlapped,
      inside_composite, inside_truth);
  ASSERT_EQ(trials, 600);
  EXPECT_GE(inside_independent, 554);
  EXPECT_LE(inside_independent, 586);
  EXPECT_GE(inside_overlapped, 554);
  EXPECT_GE(inside_composite, 554);
}

TEST(SpectralEstimates, LowCoherenceBands) {
  Eigen::VectorXd w = Eigen::VectorXd::LinSpaced(8, 1.0, 8.0), g(8);
  g << 0.9, 0.5, 0.4, 0.8, 0.7, 0.59, 0.95, 0.1;
  const std::vector<LowCoherenceBand> bands = LowCoherenceBands(w, g);
  ASSERT_EQ(bands.size(), 3u);
  EXPECT_DOUBLE_EQ(bands[0].min_frequency_rad_per_s, 2.0);
  EXPECT_DOUBLE_EQ(bands[0].max_frequency_rad_per_s, 3.0);
  EXPECT_DOUBLE_EQ(bands[0].min_coherence, 0.4);
  EXPECT_DOUBLE_EQ(bands[1].min_frequency_rad_per_s, 6.0);
  EXPECT_DOUBLE_EQ(bands[2].max_frequency_rad_per_s, 8.0);
  EXPECT_TRUE(LowCoherenceBands(w, g, 0.05).empty());
}

TEST(SpectralEstimates, InputChecks) {
  SpectralOptions o;
  o.overlap_fraction = 0.99;
  std::string why;
  EXPECT_FALSE(o.IsValid(&why));
  const Eigen::VectorXd x = Eigen::VectorXd::Ones(100);
  EXPECT_NE(testing::MessageOf<InputError>([&] {
              EstimateFrequencyResponse(x, x, 0.01,
                                        Eigen::VectorXd::Constant(1, 1.0));
            }).find("window"),
            std::string::npos);
  EXPECT_NE(testing::MessageOf<InputError>([&] {
              EstimateFrequencyResponse(x, x, 0.1,
                                        Eigen::VectorXd::Constant(1, 40.0),
                                        SpectralOptions{5.0});
            }).find("Nyquist"),
            std::string::npos);
}

}  // namespace
}  // namespace flightid

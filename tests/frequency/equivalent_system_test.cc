#include "flightid/frequency/equivalent_system.h"

#include <gtest/gtest.h>

#include <cstdio>

#include "flightid/core/error.h"
#include "flightid/frequency/spectral_estimates.h"
#include "synthetic.h"
#include "test_util.h"

namespace flightid {
namespace {

using Complex = std::complex<double>;

// q/de of the short period of synthetic.h with a pure delay:
//   K (s + 1/T_theta2) e^{-tau s} / (s^2 + 2 zeta wn s + wn^2),
//   K = Mde = -10, 1/T_theta2 = (Ma Zde - Za Mde) / Mde = 1.08 rad/s,
//   wn^2 = Za Mq - Zq Ma = 10.24 (wn = 3.2 rad/s), 2 zeta wn = -(Za + Mq) = 3.2
//   (zeta = 0.5), tau = 0.08 s.
EquivalentSystemParameters Truth() {
  EquivalentSystemParameters p;
  p.gain = -10.0;
  p.zeros_rad_per_s = {1.08};
  p.natural_frequencies_rad_per_s = {3.2};
  p.damping_ratios = {0.5};
  p.delay_s = 0.08;
  return p;
}

Complex Exact(const EquivalentSystemParameters& p, double w) {
  const Complex s(0, w);
  return p.gain * (s + p.zeros_rad_per_s[0]) * std::exp(-s * p.delay_s) /
         (s * s +
          2.0 * p.damping_ratios[0] * p.natural_frequencies_rad_per_s[0] * s +
          std::pow(p.natural_frequencies_rad_per_s[0], 2));
}

EquivalentSystemParameters Start() {
  EquivalentSystemParameters p = Truth();
  p.gain = -7.0;
  p.zeros_rad_per_s = {1.5};
  p.natural_frequencies_rad_per_s = {2.5};
  p.damping_ratios = {0.7};
  p.delay_s = 0.02;
  return p;
}

// The dB/deg sums of equivalent_system.h against the complex T(jw), and the
// short period's transfer function is this T (the truth above is derived, not
// assumed).
TEST(EquivalentSystem, ResponseIsTheComplexTransferFunction) {
  const EquivalentSystemParameters p = Truth();
  const StateSpaceModel sp = testing::ShortPeriod(testing::ShortPeriodTruth());
  for (double w : {0.3, 1.0, 3.2, 7.0, 15.0}) {
    double mag, phase;
    EquivalentSystemResponse(p, w, &mag, &phase);
    const Complex T = Exact(p, w);
    EXPECT_NEAR(mag, 20 * std::log10(std::abs(T)), 1e-12);
    EXPECT_NEAR(std::remainder(phase - std::arg(T) * 180 / M_PI, 360.0), 0.0,
                1e-10);
    // q/de of the state-space model, without the delay.
    const Eigen::MatrixXd s = sp.A;
    const Complex jw(0, w);
    const Complex det = (jw - s(0, 0)) * (jw - s(1, 1)) - s(0, 1) * s(1, 0);
    const Complex q =
        ((jw - s(0, 0)) * sp.B(1, 0) + s(1, 0) * sp.B(0, 0)) / det;
    EXPECT_NEAR(std::abs(q * std::exp(-jw * p.delay_s) - T), 0.0,
                1e-12 * std::abs(T));
  }
}

// Exact data: the fit returns the truth (to the solver's tolerance) and J ~ 0.
TEST(EquivalentSystem, RecoversTheTruthFromExactData) {
  const Eigen::VectorXd w = Eigen::VectorXd::LinSpaced(60, 0.5, 15.0);
  Eigen::VectorXcd H(w.size());
  for (Eigen::Index m = 0; m < w.size(); ++m) H[m] = Exact(Truth(), w[m]);
  const EquivalentSystemSummary s =
      FitEquivalentSystem(w, H, Eigen::VectorXd::Ones(w.size()), Start());
  std::printf("%s", s.FullReport().c_str());
  ASSERT_TRUE(s.converged) << s.BriefReport();
  EXPECT_LT(s.cost, 1e-12);
  EXPECT_NEAR(s.estimates.natural_frequencies_rad_per_s[0], 3.2, 1e-7);
  EXPECT_NEAR(s.estimates.damping_ratios[0], 0.5, 1e-7);
  EXPECT_NEAR(s.estimates.zeros_rad_per_s[0], 1.08, 1e-7);
  EXPECT_NEAR(s.estimates.delay_s, 0.08, 1e-8);
  EXPECT_NEAR(s.estimates.gain, -10.0, 1e-6);
}

// The flight: the short period driven by a random-phase multisine through a
// 0.08 s delay, q measured with white noise 0.005 rad/s over 300 s; the
// composite response of 20 and 40 s Hann windows from 0.5 to 15 rad/s;
// the LOES fit with coherence weighting. wn, zeta and tau within 1 %, J a
// good match. (Over five seeds the errors were at most 0.3 %, 0.6 % and
// 0.5 %. Adding a 10 s window, whose Hann resolution of 2 x 2 pi / 10 = 1.3
// rad/s is not small against the 3.2 rad/s half-power band, widens the
// resonance and biases zeta up by about 1 %.) (The standard errors are printed;
// they come from the residual variance of a fit whose frequency points are
// correlated, so they are not asserted against the errors.)
TEST(EquivalentSystem, RecoversFrequencyDampingAndDelayFromASpectralEstimate) {
  const double dt = 0.02, duration = 300.0, delay = 0.08;
  const int substeps = 4;
  const testing::RandomMultisine input(testing::Seed(), 0.02, dt / substeps / 2,
                                       duration + 1);
  const Eigen::Index n = static_cast<Eigen::Index>(duration / dt) + 1;
  const testing::SimulatedRecord r = testing::SimulateRk4(
      testing::ShortPeriod(testing::ShortPeriodTruth()),
      [&](double t) { return Eigen::VectorXd::Constant(1, input(t)); }, dt, n,
      substeps, delay);
  const Eigen::VectorXd q =
      r.outputs.col(1) +
      testing::WhiteNoise(n, Eigen::VectorXd::Constant(1, 0.005),
                          testing::Seed() + 1)
          .col(0);
  const Eigen::VectorXd w = Eigen::VectorXd::LinSpaced(146, 0.5, 15.0);
  const SpectralEstimate e = EstimateCompositeFrequencyResponse(
      r.inputs.col(0), q, dt, w, {20.0, 40.0});
  const EquivalentSystemSummary s =
      FitEquivalentSystem(w, e.frequency_response, e.coherence, Start());
  std::printf("%s", s.FullReport().c_str());
  ASSERT_TRUE(s.IsSolutionUsable()) << s.BriefReport();
  EXPECT_TRUE(s.IsGoodMatch());
  EXPECT_NEAR(s.estimates.natural_frequencies_rad_per_s[0] / 3.2, 1.0, 0.01);
  EXPECT_NEAR(s.estimates.damping_ratios[0] / 0.5, 1.0, 0.01);
  EXPECT_NEAR(s.estimates.delay_s / delay, 1.0, 0.01);
  // Without the delay the same structure cannot match the phase: J grows.
  EquivalentSystemOptions no_delay;
  no_delay.estimate_delay = false;
  EquivalentSystemParameters start = Start();
  start.delay_s = 0.0;
  const EquivalentSystemSummary without = FitEquivalentSystem(
      w, e.frequency_response, e.coherence, start, no_delay);
  std::printf("  without the delay: %s\n", without.BriefReport().c_str());
  EXPECT_GT(without.cost, 10.0 * s.cost);
}

TEST(EquivalentSystem, ChecksItsInputs) {
  EquivalentSystemParameters p = Truth();
  p.damping_ratios.clear();
  std::string why;
  EXPECT_FALSE(p.IsValid(&why));
  EXPECT_NE(why.find("damping"), std::string::npos);
  EquivalentSystemOptions o;
  o.max_frequency_rad_per_s = -1;
  EXPECT_FALSE(o.IsValid(&why));
  const Eigen::VectorXd w = Eigen::VectorXd::LinSpaced(2, 1.0, 2.0);
  EXPECT_NE(testing::MessageOf<InputError>([&] {
              FitEquivalentSystem(w, Eigen::VectorXcd::Ones(2),
                                  Eigen::VectorXd::Ones(2), Truth());
            }).find("frequencies in the band"),
            std::string::npos);
}

}  // namespace
}  // namespace flightid

#include "flightid/modes/mode_uncertainty.h"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <random>

#include "flightid/models/linear_models.h"
#include "test_util.h"

namespace flightid {
namespace {

// The first-order intervals against a Monte Carlo over the parameter
// distribution: for a small covariance the delta method is accurate, so the
// sampled standard deviations of wn and zeta must match within the Monte
// Carlo's own uncertainty (4000 samples: 1/sqrt(2*3999) = 1.1 %; 5 % allows for
// the curvature of the maps).
TEST(ModeUncertainty, FirstOrderIntervalsMatchMonteCarlo) {
  FlightCondition fc;
  fc.airspeed = 70.0;
  auto model_of = [&](const Eigen::VectorXd& t) {
    LongitudinalStabilityDerivatives d;
    d.Xu = t[0], d.Zu = t[1], d.Za = t[2], d.Ma = t[3], d.Madot = -0.3,
    d.Mq = t[4], d.Xa = 2.0;
    return LongitudinalStabilityModel(fc, d);
  };
  Eigen::VectorXd theta(5);
  theta << -0.04, -0.25, -65.0, -4.2, -1.1;
  Eigen::VectorXd sigma(5);
  sigma << 0.002, 0.01, 1.5, 0.08, 0.04;
  Eigen::MatrixXd cov = sigma.cwiseProduct(sigma).asDiagonal();
  cov(2, 3) = cov(3, 2) = 0.5 * sigma[2] * sigma[3];  // some correlation
  const auto modes = ModesWithUncertainty(
      [&](const Eigen::VectorXd& t) { return model_of(t).A; }, theta, cov,
      model_of(theta));
  ASSERT_EQ(modes.size(), 2u);
  const Eigen::MatrixXd L = cov.llt().matrixL();
  std::mt19937 rng(testing::Seed());
  std::normal_distribution<double> normal;
  constexpr int kSamples = 4000;
  for (size_t m = 0; m < modes.size(); ++m) {
    double s1 = 0, s2 = 0, z1 = 0, z2 = 0;
    for (int k = 0; k < kSamples; ++k) {
      Eigen::VectorXd e(5);
      for (int i = 0; i < 5; ++i) e[i] = normal(rng);
      const ModalAnalysis a = AnalyzeModes(model_of(theta + L * e));
      const Mode* mode = a.Find(modes[m].mode.kind);
      ASSERT_NE(mode, nullptr);
      s1 += mode->characteristics.natural_frequency,
          s2 += std::pow(mode->characteristics.natural_frequency, 2);
      z1 += mode->characteristics.damping_ratio,
          z2 += std::pow(mode->characteristics.damping_ratio, 2);
    }
    const double sd_wn = std::sqrt((s2 - s1 * s1 / kSamples) / (kSamples - 1));
    const double sd_zeta =
        std::sqrt((z2 - z1 * z1 / kSamples) / (kSamples - 1));
    std::printf(
        "  %-12s wn sigma: first order %.4g, Monte Carlo %.4g; zeta sigma: "
        "%.4g vs %.4g\n",
        DisplayName(modes[m].mode.kind).c_str(),
        modes[m].natural_frequency_sigma, sd_wn, modes[m].damping_ratio_sigma,
        sd_zeta);
    EXPECT_NEAR(modes[m].natural_frequency_sigma / sd_wn, 1.0, 0.05);
    EXPECT_NEAR(modes[m].damping_ratio_sigma / sd_zeta, 1.0, 0.05);
  }
}

}  // namespace
}  // namespace flightid

#include "flightid/frequency/frequency_regression.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <random>

#include "flightid/core/error.h"
#include "synthetic.h"
#include "test_util.h"

namespace flightid {
namespace {

// Z = X theta + v with v circular complex Gaussian, E|v|^2 = sigma^2 (Re and Im
// independent, each sigma^2 / 2), X fixed: the estimates' scatter over 400
// draws must match the reported standard errors and s^2 must estimate
// sigma^2 / 2 (frequency_regression.h).
// Bands: the sample deviation of 400 draws over the true sigma is
// sqrt(chi^2_399 / 399), 1 +- 3.29 / sqrt(798) = 1 +- 0.117 at 0.1 % two-sided;
// the reported sigma varies with s^2 by sqrt(1/(2(2M - p))) = 7 % per draw,
// its RMS over 400 draws by 0.4 %: the ratio must lie in [0.87, 1.13]. The
// mean of s^2 / (sigma^2/2) has deviation sqrt(2/(2M - p)) / sqrt(400) =
// 0.72 %: within 3 % (4 sigma).
TEST(FrequencyRegression, ScatterMatchesTheCramerRaoCovariance) {
  std::mt19937 rng(testing::Seed());
  std::normal_distribution<double> normal;
  const Eigen::Index M = 50, p = 3;
  Eigen::MatrixXcd X(M, p);
  for (Eigen::Index m = 0; m < M; ++m)
    for (Eigen::Index c = 0; c < p; ++c)
      X(m, c) = std::complex<double>(normal(rng), normal(rng)) *
                (1.0 + static_cast<double>(c));
  // Some correlation between the columns.
  X.col(2) += 0.7 * X.col(0);
  Eigen::VectorXd theta(p);
  theta << 1.5, -0.3, 4.0;
  const double sigma = 0.8;
  constexpr int kDraws = 400;
  Eigen::MatrixXd estimates(kDraws, p);
  Eigen::VectorXd mean_variance = Eigen::VectorXd::Zero(p);
  double mean_s2 = 0;
  for (int d = 0; d < kDraws; ++d) {
    Eigen::VectorXcd Z = X * theta;
    for (Eigen::Index m = 0; m < M; ++m)
      Z[m] += sigma / std::sqrt(2.0) *
              std::complex<double>(normal(rng), normal(rng));
    const FrequencyRegressionSummary s = SolveFrequencyRegression(X, Z);
    ASSERT_TRUE(s.IsSolutionUsable()) << s.message;
    estimates.row(d) = s.estimates.transpose();
    mean_variance += s.standard_errors.cwiseAbs2() / kDraws;
    mean_s2 += s.residual_variance / kDraws;
  }
  Eigen::VectorXd mean, deviation;
  testing::MeanAndDeviation(estimates, &mean, &deviation);
  for (Eigen::Index c = 0; c < p; ++c) {
    const double ratio = deviation[c] / std::sqrt(mean_variance[c]);
    std::printf("  theta_%d: scatter / sigma %.3f, bias / sigma %.3f\n",
                static_cast<int>(c), ratio,
                (mean[c] - theta[c]) / std::sqrt(mean_variance[c]));
    EXPECT_GT(ratio, 0.87);
    EXPECT_LT(ratio, 1.13);
    // The mean of 400 draws: deviation sigma / 20; 4 of them.
    EXPECT_NEAR(mean[c], theta[c], 4.0 * std::sqrt(mean_variance[c]) / 20.0);
  }
  EXPECT_NEAR(mean_s2 / (0.5 * sigma * sigma), 1.0, 0.03);
}

// The noise-free short period, transformed with the cubic rule: the
// regression recovers A and B to the quadrature error. The record stops at
// 8 s, in the middle of the maneuver (x(T) != 0): with the end terms
// x(T) e^{-jwT} - x(0) the transform of x' is exact, without them it is not
// and the estimates are visibly wrong.
// Tolerance: the cubic rule's relative error here is below dt^4 max|x''''| T
// / (24 |X|) ~ 1e-7 of the transforms (fourier_transform.h) and RK4's below
// 1e-10; 1e-5 of each parameter leaves room for the conditioning of the
// regression (Re(X^H X) scaled: condition number ~ 10^2).
TEST(FrequencyRegression, ShortPeriodStateEquationsFromNoiseFreeData) {
  const Eigen::VectorXd truth = testing::ShortPeriodTruth();
  const StateSpaceModel model = testing::ShortPeriod(truth);
  const testing::Multisine input;
  const double dt = 0.02;
  const Eigen::Index n = 401;  // 8 s
  const testing::SimulatedRecord r = testing::SimulateRk4(
      model, [&](double t) { return Eigen::VectorXd::Constant(1, input(t)); },
      dt, n);
  const FrequencyBand band =
      FrequencyBand::WithRecordResolution(0.5, 12.0, (n - 1) * dt);
  const Eigen::VectorXd w = band.Frequencies();
  StateEquationRegressionOptions options;
  options.transform.rule = FourierRule::kCubic;
  const StateEquationEstimate e =
      EstimateStateEquations(r.states, r.inputs, dt, w, options);
  Eigen::VectorXd estimate(6);
  estimate << e.A(0, 0), e.A(0, 1), e.A(1, 0), e.A(1, 1), e.B(0, 0), e.B(1, 0);
  const double worst =
      ((estimate - truth).cwiseAbs().array() / truth.cwiseAbs().array())
          .maxCoeff();
  std::printf("  with end terms: worst relative error %.3g (%s)\n", worst,
              e.equations[1].BriefReport().c_str());
  EXPECT_LT(worst, 1e-5);
  options.end_terms = false;
  const StateEquationEstimate without =
      EstimateStateEquations(r.states, r.inputs, dt, w, options);
  Eigen::VectorXd biased(6);
  biased << without.A(0, 0), without.A(0, 1), without.A(1, 0), without.A(1, 1),
      without.B(0, 0), without.B(1, 0);
  const double worst_without =
      ((biased - truth).cwiseAbs().array() / truth.cwiseAbs().array())
          .maxCoeff();
  std::printf("  without end terms: worst relative error %.3g\n",
              worst_without);
  EXPECT_GT(worst_without, 1e-2);
}

TEST(FrequencyRegression, RejectsBadShapesAndCollinearRegressors) {
  Eigen::MatrixXcd X = Eigen::MatrixXcd::Random(10, 2);
  EXPECT_NE(testing::MessageOf<InputError>([&] {
              SolveFrequencyRegression(X, Eigen::VectorXcd::Random(9));
            }).find("rows"),
            std::string::npos);
  X.col(1) = 2.0 * X.col(0);
  const FrequencyRegressionSummary s =
      SolveFrequencyRegression(X, Eigen::VectorXcd::Random(10));
  EXPECT_FALSE(s.IsSolutionUsable());
  EXPECT_NE(s.message.find("collinear"), std::string::npos);
  FrequencyRegressionOptions bad;
  bad.max_condition_number = 0.5;
  std::string why;
  EXPECT_FALSE(bad.IsValid(&why));
}

}  // namespace
}  // namespace flightid

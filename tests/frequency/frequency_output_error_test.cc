#include "flightid/frequency/frequency_output_error.h"

#include <ceres/gradient_checker.h>
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cstdio>

#include "flightid/frequency/fourier_transform.h"
#include "synthetic.h"
#include "test_util.h"

namespace flightid {
namespace {

// The short period with all six entries of A and B free (nominal zero there).
ParameterizedStateSpace ShortPeriodStructure() {
  ParameterizedStateSpace p;
  p.nominal = testing::ShortPeriod(Eigen::VectorXd::Zero(6));
  p.parameter_names = {"Za", "Zq", "Ma", "Mq", "Zde", "Mde"};
  p.entries = {
      {StateSpaceMatrix::kA, 0, 0, 0}, {StateSpaceMatrix::kA, 0, 1, 1},
      {StateSpaceMatrix::kA, 1, 0, 2}, {StateSpaceMatrix::kA, 1, 1, 3},
      {StateSpaceMatrix::kB, 0, 0, 4}, {StateSpaceMatrix::kB, 1, 0, 5}};
  return p;
}

// The real-arithmetic solve of transfer_function.h against Eigen's complex LU.
TEST(TransferFunction, MatchesTheComplexSolve) {
  StateSpaceModel m = testing::ShortPeriod(testing::ShortPeriodTruth());
  m.C.resize(3, 2);
  m.C << 1, 0, 0, 1, 0.3, -2.0;
  m.D = Eigen::MatrixXd::Constant(3, 1, 0.1);
  m.outputs.push_back({"nz", "m/s^2"});
  for (double w : {0.1, 1.0, 3.19, 20.0}) {
    const Eigen::MatrixXcd jwA =
        std::complex<double>(0, w) * Eigen::MatrixXcd::Identity(2, 2) -
        m.A.cast<std::complex<double>>();
    const Eigen::MatrixXcd expected =
        m.C.cast<std::complex<double>>() *
            jwA.partialPivLu().solve(m.B.cast<std::complex<double>>()) +
        m.D.cast<std::complex<double>>();
    EXPECT_LE((FrequencyResponse(m, w) - expected).cwiseAbs().maxCoeff(),
              1e-14 * expected.cwiseAbs().maxCoeff());
  }
}

// ceres::GradientChecker: the Jet Jacobian of the residual (and of its
// weighted wrapper) against central differences, away from the truth.
TEST(FrequencyOutputError, JacobiansAgreeWithFiniteDifferences) {
  auto model =
      std::make_shared<const ParameterizedStateSpace>(ShortPeriodStructure());
  Eigen::VectorXcd U(1), Z(2);
  U << std::complex<double>(0.3, -0.2);
  Z << std::complex<double>(0.01, 0.02), std::complex<double>(-0.1, 0.05);
  std::unique_ptr<ceres::CostFunction> cost(
      FrequencyResponseResidual::Create(model, 2.5, U, Z));
  Eigen::VectorXd theta = 1.3 * testing::ShortPeriodTruth();
  const double* blocks[] = {theta.data()};
  ceres::NumericDiffOptions numeric;
  ceres::GradientChecker::ProbeResults results;
  const ceres::GradientChecker checker(
      cost.get(),
      static_cast<const std::vector<const ceres::Manifold*>*>(nullptr),
      numeric);
  EXPECT_TRUE(checker.Probe(blocks, 1e-7, &results)) << results.error_log;
  Eigen::VectorXd weights(4);
  weights << 100.0, 100.0, 3.0, 3.0;
  const ResidualWeightedCostFunction weighted(
      std::unique_ptr<ceres::CostFunction>(
          FrequencyResponseResidual::Create(model, 2.5, U, Z)),
      weights);
  const ceres::GradientChecker weighted_checker(
      &weighted,
      static_cast<const std::vector<const ceres::Manifold*>*>(nullptr),
      numeric);
  EXPECT_TRUE(weighted_checker.Probe(blocks, 1e-7, &results))
      << results.error_log;
}

// A simulated short period with white measurement noise on alpha and q.
struct ShortPeriodFlight {
  static constexpr double kDt = 0.02;
  static constexpr Eigen::Index kSamples = 1251;  // 25 s, quiet after 15 s
  testing::SimulatedRecord clean;
  Eigen::VectorXd w, sigma;
  ShortPeriodFlight() {
    const testing::Multisine input;
    clean = testing::SimulateRk4(
        testing::ShortPeriod(testing::ShortPeriodTruth()),
        [&](double t) { return Eigen::VectorXd::Constant(1, input(t)); }, kDt,
        kSamples);
    // Bins of the Euler sum over N samples, 2 pi m / (N dt): the noise
    // transforms are then exactly uncorrelated over frequency.
    FrequencyBand band;
    band.spacing_rad_per_s = 2 * M_PI / (kSamples * kDt);
    band.min_frequency_rad_per_s = 2 * band.spacing_rad_per_s;
    band.max_frequency_rad_per_s = 12.0;
    w = band.Frequencies();
    sigma.resize(2);
    sigma << 0.002, 0.005;  // rad, rad/s
  }
  FrequencyOutputErrorSummary Fit(unsigned seed) const {
    const Eigen::MatrixXd z =
        clean.outputs + testing::WhiteNoise(kSamples, sigma, seed);
    const Eigen::MatrixXcd U = FiniteFourierTransform(clean.inputs, kDt, w);
    const Eigen::MatrixXcd Z = FiniteFourierTransform(z, kDt, w);
    return EstimateFrequencyOutputError(
        ShortPeriodStructure(), 1.3 * testing::ShortPeriodTruth(), w, U, Z);
  }
};

// One flight: every estimate within 3 sigma of the truth, and R near its
// expectation dt^2 N r_i (Euler sums of white noise).
TEST(FrequencyOutputError, RecoversTheShortPeriodWithinThreeSigma) {
  const ShortPeriodFlight flight;
  const FrequencyOutputErrorSummary s = flight.Fit(testing::Seed());
  std::printf("%s", s.FullReport().c_str());
  ASSERT_TRUE(s.IsSolutionUsable()) << s.BriefReport();
  EXPECT_EQ(s.termination, FrequencyOutputErrorTermination::kConverged);
  const Eigen::VectorXd truth = testing::ShortPeriodTruth();
  for (int i = 0; i < 6; ++i)
    EXPECT_LE(std::abs(s.estimates[i] - truth[i]), 3.0 * s.standard_errors[i])
        << s.parameter_names[static_cast<size_t>(i)];
}

// 30 flights with independent noise: the scatter of each estimate over its
// RMS reported sigma. For 30 draws the sample deviation over the true one is
// sqrt(chi^2_29 / 29), in [0.594, 1.447] with probability 99.9 % (chi^2_29
// quantiles 10.23 and 60.73 at 0.05 % and 99.95 %). The spectral noise
// variance R_i (2M real components each) has relative deviation 1/sqrt(M)
// per flight, 1/sqrt(30 M) = 2.6 % for the mean of 30: within 12 % (4.5 of
// those) of its expectation (1 - p / (2 M n_y)) dt^2 N r_i (the maximum-
// likelihood R is low by the p parameters fitted to 2 M n_y real residuals).
// (With 300 flights instead of 30 the six ratios were 0.96 .. 1.07.)
TEST(FrequencyOutputError, ScatterOverThirtyFlightsMatchesTheCramerRaoBounds) {
  const ShortPeriodFlight flight;
  constexpr int kFlights = 30;
  Eigen::MatrixXd estimates(kFlights, 6);
  Eigen::VectorXd mean_variance = Eigen::VectorXd::Zero(6);
  Eigen::VectorXd mean_R = Eigen::VectorXd::Zero(2);
  for (int f = 0; f < kFlights; ++f) {
    const FrequencyOutputErrorSummary s = flight.Fit(testing::Seed() + 1 + f);
    ASSERT_TRUE(s.IsSolutionUsable()) << s.BriefReport();
    estimates.row(f) = s.estimates.transpose();
    mean_variance += s.standard_errors.cwiseAbs2() / kFlights;
    mean_R += s.noise_spectral_variance / kFlights;
  }
  Eigen::VectorXd mean, deviation;
  testing::MeanAndDeviation(estimates, &mean, &deviation);
  const Eigen::VectorXd truth = testing::ShortPeriodTruth();
  const char* names[] = {"Za", "Zq", "Ma", "Mq", "Zde", "Mde"};
  for (int i = 0; i < 6; ++i) {
    const double sigma = std::sqrt(mean_variance[i]);
    const double ratio = deviation[i] / sigma;
    std::printf("  %-4s truth %8.4f mean %8.4f sigma %.4f scatter/sigma %.3f\n",
                names[i], truth[i], mean[i], sigma, ratio);
    EXPECT_GT(ratio, 0.594) << names[i];
    EXPECT_LT(ratio, 1.447) << names[i];
    // The mean of 30: deviation sigma / sqrt(30); 3.5 of them.
    EXPECT_NEAR(mean[i], truth[i], 3.5 * sigma / std::sqrt(30.0)) << names[i];
  }
  for (int i = 0; i < 2; ++i) {
    const double dof =
        1.0 - 6.0 / (2.0 * static_cast<double>(flight.w.size()) * 2);
    const double expected = dof * std::pow(ShortPeriodFlight::kDt, 2) *
                            ShortPeriodFlight::kSamples *
                            std::pow(flight.sigma[i], 2);
    std::printf("  R_%d mean %.4g, expected %.4g\n", i, mean_R[i], expected);
    EXPECT_NEAR(mean_R[i] / expected, 1.0, 0.12);
  }
}

TEST(FrequencyOutputError, ChecksOptionsAndModel) {
  FrequencyOutputErrorOptions o;
  std::string why;
  EXPECT_TRUE(o.IsValid(&why)) << why;
  o.estimate_noise = false;
  EXPECT_FALSE(o.IsValid(&why));
  ParameterizedStateSpace p = ShortPeriodStructure();
  p.entries[0].row = 5;
  EXPECT_FALSE(p.IsValid(&why));
  EXPECT_NE(why.find("outside"), std::string::npos);
  p = ShortPeriodStructure();
  p.parameter_names.push_back("unused");
  EXPECT_FALSE(p.IsValid(&why));
  EXPECT_NE(why.find("unused"), std::string::npos);
}

}  // namespace
}  // namespace flightid

#include "flightid/identify/output_error.h"

#include <gtest/gtest.h>

#include <cmath>

#include "flightid/core/error.h"
#include "flightid/identify/cost_functions/segment_cost.h"
#include "flightid/io/model_file.h"
#include "synthetic.h"

namespace flightid {
namespace {

// The ATTAS estimates (Jategaonkar 2015) as the truth of a synthetic
// short-period aircraft.
const std::vector<double> kTruth = {-8.98779e-3, -0.483362, 0.104198, 0.676322,
                                    0.475234,    -4.92651,  -2.00573, -7.20806};

testing::SyntheticOptions ShortPeriod(unsigned seed, double start_factor) {
  testing::SyntheticOptions o;
  o.model_file = "datasets/models/short_period_bias.yaml";
  o.truth = kTruth;
  for (double v : kTruth) o.start.push_back(v * start_factor);
  o.noise_sigma = {0.0015, 0.003};  // rad, rad/s: the ATTAS residual levels
  o.seed = seed;
  o.segments = 2;
  return o;
}

// Start values 30 % off; the estimates must lie within 3 standard errors of the
// truth, and the estimated noise variances near the simulated ones.
TEST(OutputError, RecoversTheTruthWithin3SigmaFrom30PercentOff) {
  const Experiment e = testing::MakeSyntheticExperiment(ShortPeriod(11, 1.3));
  const FitSummary s = EstimateOutputError(e, OutputErrorOptions());
  ASSERT_TRUE(s.converged()) << s.FullReport();
  EXPECT_TRUE(s.IsSolutionUsable());
  for (size_t i = 0; i < kTruth.size(); ++i) {
    const auto& est = s.estimates[i];
    EXPECT_LT(std::abs(est.value - kTruth[i]), 3.0 * est.standard_error)
        << est.name << " = " << est.value << " +- " << est.standard_error
        << ", truth " << kTruth[i];
    std::printf(
        "  %-4s truth %-10.6g estimate %-10.6g  sigma %-9.3g  (%+.2f sigma)\n",
        est.name.c_str(), kTruth[i], est.value, est.standard_error,
        (est.value - kTruth[i]) / est.standard_error);
  }
  // R from 2 x 501 samples per output: relative standard error of a variance
  // sqrt(2/1002) = 4.5 %.
  EXPECT_NEAR(s.noise_variance[0] / (0.0015 * 0.0015), 1.0, 4 * 0.045);
  EXPECT_NEAR(s.noise_variance[1] / (0.003 * 0.003), 1.0, 4 * 0.045);
  // With white noise the colored-residual correction changes little.
  for (size_t i = 0; i < kTruth.size(); ++i) {
    EXPECT_NEAR(
        s.estimates[i].corrected_standard_error / s.estimates[i].standard_error,
        1.0, 0.3);
  }
}

TEST(OutputError, EstimatedInitialStatesAndBiases) {
  testing::SyntheticOptions o = ShortPeriod(5, 1.2);
  o.estimate_initial_state = true;
  Experiment e = testing::MakeSyntheticExperiment(o);
  // A constant offset of 0.01 rad on the measured alpha of segment 1, estimated
  // as a bias.
  e.segments[0].measured.col(0).array() += 0.01;
  for (auto& seg : e.segments) seg.bias_outputs = {0};
  // Z0 and a bias on alpha are not separable if both are free everywhere; fix
  // Z0 at the truth.
  e.parameters[0].free = false;
  e.parameters[0].value = kTruth[0];
  const FitSummary s = EstimateOutputError(e, OutputErrorOptions());
  ASSERT_TRUE(s.converged()) << s.FullReport();
  int biases = 0;
  for (const auto& est : s.estimates) {
    if (est.kind == ParameterKind::kBias) {
      const double truth = est.segment == "m1" ? 0.01 : 0.0;
      EXPECT_LT(std::abs(est.value - truth), 3 * est.standard_error)
          << est.name << " " << est.segment;
      ++biases;
    }
    if (est.kind == ParameterKind::kInitialState) {
      EXPECT_LT(std::abs(est.value), 3 * est.standard_error) << est.name;
    }
  }
  EXPECT_EQ(biases, 2);
}

// Without elevator input Mde and Zde cannot be determined: they are named, not
// printed.
TEST(OutputError, UnexcitedParametersAreReportedAsNotIdentifiable) {
  Experiment e = testing::MakeSyntheticExperiment(ShortPeriod(3, 1.1));
  for (auto& seg : e.segments) {
    seg.inputs.setZero();
    seg.initial_state << 0.02,
        0.01;  // a free response still shows the short period
  }
  const FitSummary s = EstimateOutputError(e, OutputErrorOptions());
  EXPECT_FALSE(s.estimates[3].identifiable);  // Zde
  EXPECT_FALSE(s.estimates[7].identifiable);  // Mde
  EXPECT_TRUE(std::isnan(s.estimates[7].standard_error));
  EXPECT_FALSE(s.IsSolutionUsable());
  bool named = false;
  for (const auto& w : s.warnings)
    named = named || w.find("Mde is not identifiable") != std::string::npos;
  EXPECT_TRUE(named) << s.FullReport();
}

TEST(OutputError, BoundsAndPriors) {
  Experiment e = testing::MakeSyntheticExperiment(ShortPeriod(8, 1.0));
  e.parameters[6].upper =
      -2.2;  // Mq: truth -2.006 lies outside, so the bound is active
  e.parameters[6].value = -2.5;
  e.parameters[5].prior_mean = kTruth[5];  // a tight prior on Ma
  e.parameters[5].prior_sigma = 1e-4;
  const FitSummary s = EstimateOutputError(e, OutputErrorOptions());
  EXPECT_TRUE(s.estimates[6].at_bound);
  EXPECT_NEAR(s.estimates[6].value, -2.2, 1e-9);
  EXPECT_LT(s.estimates[5].standard_error,
            1e-4 * 1.0001);  // the prior dominates the information
}

TEST(OutputError, DivergingStartIsANumericalErrorNamingTheTime) {
  std::vector<double> start = kTruth;
  start[5] = +400.0;  // Ma > 0: lambda ~ +20 1/s, e^(20 t) overflows a double
                      // within 40 s
  testing::SyntheticOptions o = ShortPeriod(2, 1.0);
  o.start = start;
  o.duration_s = 60;
  const Experiment e = testing::MakeSyntheticExperiment(o);
  OutputErrorOptions plain;
  plain.multiple_shooting = MultipleShootingMode::kNever;
  try {
    EstimateOutputError(e, plain);
    FAIL() << "expected a NumericalError";
  } catch (const NumericalError& err) {
    EXPECT_NE(std::string(err.what())
                  .find(": segment m1 (synthetic): the simulation with the "
                        "start values diverges"),
              std::string::npos)
        << err.what();
  }
}

// A statically unstable aircraft (Ma = +2 1/s^2: a real root near +0.43 1/s; 6
// s of data, in which alpha grows 13-fold), start values 30 % off: multiple
// shooting (12 pieces of 1 s) recovers every parameter within 3 sigma of the
// truth and says what it did.
TEST(OutputError, UnstableAircraftByMultipleShooting) {
  std::vector<double> truth = kTruth;
  truth[5] = 2.0;
  testing::SyntheticOptions o = ShortPeriod(4, 1.0);
  o.truth = truth;
  o.start.clear();
  for (double v : truth) o.start.push_back(1.3 * v);
  o.duration_s = 6.0;
  const Experiment e = testing::MakeSyntheticExperiment(o);
  OutputErrorOptions options;
  options.multiple_shooting = MultipleShootingMode::kAlways;
  const FitSummary s = EstimateOutputError(e, options);
  ASSERT_TRUE(s.converged()) << s.FullReport();
  EXPECT_NE(s.warnings.at(0).find("multiple shooting: 12 pieces"),
            std::string::npos)
      << s.warnings[0];
  for (size_t i = 0; i < truth.size(); ++i) {
    const auto& est = s.estimates[i];
    std::printf(
        "  %-4s truth %-10.6g estimate %-10.6g sigma %-9.3g (%+.2f sigma)\n",
        est.name.c_str(), truth[i], est.value, est.standard_error,
        (est.value - truth[i]) / est.standard_error);
    EXPECT_LT(std::abs(est.value - truth[i]), 3.0 * est.standard_error)
        << est.name;
  }
}

// Start values so poor (Ma = +8 instead of -4.9) that the simulation runs away
// from the data: plain output error cannot start; the automatic switch to
// multiple shooting finds the region of the optimum, and plain output error
// from there gives the maximum-likelihood estimates.
TEST(OutputError, RunawayStartSwitchesToMultipleShooting) {
  std::vector<double> start = kTruth;
  start[5] = 8.0;
  testing::SyntheticOptions o = ShortPeriod(6, 1.0);
  o.start = start;
  const Experiment e = testing::MakeSyntheticExperiment(o);
  OutputErrorOptions plain;
  plain.multiple_shooting = MultipleShootingMode::kNever;
  EXPECT_THROW(EstimateOutputError(e, plain), NumericalError);
  const FitSummary s = EstimateOutputError(e, OutputErrorOptions());
  ASSERT_TRUE(s.converged()) << s.FullReport();
  EXPECT_NE(s.warnings.at(0).find("switched to multiple shooting"),
            std::string::npos)
      << s.warnings[0];
  for (size_t i = 0; i < kTruth.size(); ++i) {
    EXPECT_LT(std::abs(s.estimates[i].value - kTruth[i]),
              3.0 * s.estimates[i].standard_error)
        << s.estimates[i].name;
  }
}

TEST(OutputError, OptionsCheck) {
  OutputErrorOptions o;
  std::string why;
  EXPECT_TRUE(o.IsValid(&why));
  o.estimate_noise = false;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("noise"), std::string::npos);
}

}  // namespace
}  // namespace flightid

namespace flightid {
namespace {

// Spikes of 25 sigma on 3 % of the samples (a recorder's dropouts and
// glitches): the Huber M-estimate stays within 3 sigma of the truth and closer
// to it than plain least squares.
TEST(OutputError, RobustLossResistsOutliers) {
  testing::SyntheticOptions o;
  o.model_file = "datasets/models/short_period_bias.yaml";
  o.truth = {-8.98779e-3, -0.483362, 0.104198, 0.676322,
             0.475234,    -4.92651,  -2.00573, -7.20806};
  for (double v : o.truth) o.start.push_back(1.2 * v);
  o.noise_sigma = {0.0015, 0.003};
  o.seed = 23;
  Experiment e = testing::MakeSyntheticExperiment(o);
  Eigen::MatrixXd& z = e.segments[0].measured;
  for (Eigen::Index k = 7; k < z.rows(); k += 33) {
    z(k, 0) += 25 * 0.0015 * (k % 2 ? 1 : -1);
    z(k, 1) += 25 * 0.003;
  }
  OutputErrorOptions robust;
  robust.robust_loss = RobustLoss::kHuber;
  const FitSummary plain = EstimateOutputError(e, OutputErrorOptions());
  const FitSummary huber = EstimateOutputError(e, robust);
  ASSERT_TRUE(plain.converged() && huber.converged()) << huber.FullReport();
  double plain_error = 0, huber_error = 0;
  for (size_t i = 0; i < o.truth.size(); ++i) {
    const auto& h = huber.estimates[i];
    EXPECT_LT(std::abs(h.value - o.truth[i]), 3.0 * h.standard_error)
        << h.name << " = " << h.value << " +- " << h.standard_error;
    plain_error +=
        std::pow((plain.estimates[i].value - o.truth[i]) / h.standard_error, 2);
    huber_error += std::pow((h.value - o.truth[i]) / h.standard_error, 2);
  }
  EXPECT_LT(huber_error, plain_error);
  // 3 % of the samples are spikes: about that many are down-weighted.
  EXPECT_GT(huber.downweighted_fraction, 0.02);
  EXPECT_LT(huber.downweighted_fraction, 0.08);
  std::printf(
      "  error^2 in sigmas: plain %.2f, huber %.2f; %.1f %% weighted "
      "below 0.5\n",
      plain_error, huber_error, 100 * huber.downweighted_fraction);
}

}  // namespace
}  // namespace flightid

namespace flightid {
namespace {

// A numerical fault in mid-fit: the control power is sqrt(K), and the first
// Gauss-Newton step from K = 400 (truth 51.84, sqrt 7.2) lands at
// K = -K0 + 2 sqrt(K0) 7.2 = -112, where the simulation is NaN. The cost must
// refuse that point (not return NaN residuals), the solver must reject the
// step and go on, and the fit must still recover the truth.
TEST(OutputError, RejectsStepsWhereTheSimulationIsNotFinite) {
  SyntheticExperimentOptions o;
  o.model = io::ParseModelFile(R"(states: {alpha: rad, q: rad/s}
inputs: {de: rad}
parameters:
  Za:  {value: -0.48}
  Ma:  {value: -4.9}
  Mq:  {value: -2.0}
  K:   {value: 51.84}
equations:
  - alpha_dot = Za*alpha + q + 0.1*de
  - q_dot = Ma*alpha + Mq*q - sqrt(K)*de
outputs: {alpha: rad, q: rad/s}
)",
                               "sqrt.yaml");
  o.truth = {-0.48, -4.9, -2.0, 51.84};
  o.start = {-0.48, -4.9, -2.0, 400.0};
  o.noise_sigma = {0.0015, 0.003};
  o.seed = 29;
  const Experiment e = MakeSyntheticExperiment(o);

  SharedProblem shared;
  shared.model = e.model.get();
  shared.outputs = e.fit_outputs;
  shared.parameter_values = o.start;
  shared.free_parameters = {0, 1, 2, 3};
  const SegmentCost cost(&shared, &e.segments[0], SegmentLayout());
  std::vector<double> at_nan = {-0.48, -4.9, -2.0, -112.0};
  std::vector<double*> blocks = {at_nan.data()};
  std::vector<double> r(static_cast<size_t>(cost.num_residuals()));
  EXPECT_FALSE(cost.Evaluate(blocks.data(), r.data(), nullptr));

  OutputErrorOptions options;
  options.multiple_shooting = MultipleShootingMode::kNever;
  const FitSummary s = EstimateOutputError(e, options);
  ASSERT_TRUE(s.converged()) << s.FullReport();
  EXPECT_GE(s.history.front().rejected_steps, 1);
  for (size_t i = 0; i < o.truth.size(); ++i) {
    const auto& est = s.estimates[i];
    EXPECT_LT(std::abs(est.value - o.truth[i]), 3.0 * est.standard_error)
        << est.name << " = " << est.value << " +- " << est.standard_error;
  }
}

}  // namespace
}  // namespace flightid

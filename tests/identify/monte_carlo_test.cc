// Monte Carlo over noise realizations: the reported Cramer-Rao standard errors
// must match the observed scatter of the estimates, and the 95 % intervals must
// cover the truth about 95 % of the time.
#include "flightid/identify/monte_carlo.h"

#include <gtest/gtest.h>

#include <cmath>

#include "flightid/identify/output_error.h"
#include "synthetic.h"
#include "test_util.h"

namespace flightid {
namespace {

TEST(MonteCarlo, StandardErrorsMatchTheScatterAndIntervalsCover) {
  const std::vector<double> truth = {-8.98779e-3, -0.483362, 0.104198,
                                     0.676322,    0.475234,  -4.92651,
                                     -2.00573,    -7.20806};
  constexpr int kRuns = 200;
  const size_t p = truth.size();
  std::vector<double> sum(p, 0), sum2(p, 0), reported(p, 0);
  int covered = 0, trials = 0;
  for (int run = 0; run < kRuns; ++run) {
    testing::SyntheticOptions o;
    o.model_file = "datasets/models/short_period_bias.yaml";
    o.truth = truth;
    for (double v : truth) o.start.push_back(1.1 * v);
    o.noise_sigma = {0.0015, 0.003};
    o.seed = testing::Seed() + static_cast<unsigned>(run);
    o.duration_s = 12.0;
    const OutputErrorSummary s = EstimateOutputError(
        testing::MakeSyntheticExperiment(o), OutputErrorOptions());
    ASSERT_TRUE(s.converged) << "run " << run << ": " << s.termination;
    for (size_t i = 0; i < p; ++i) {
      const double d = s.estimates[i].value - truth[i];
      sum[i] += d;
      sum2[i] += d * d;
      reported[i] += s.estimates[i].standard_error / kRuns;
      covered += std::abs(d) < 1.959964 * s.estimates[i].standard_error;
      ++trials;
    }
  }
  // With 200 runs a sample standard deviation has a relative standard error of
  // 1/sqrt(2 * 199) = 5 %: the 20 % band is a 4-sigma band.
  for (size_t i = 0; i < p; ++i) {
    const double mean = sum[i] / kRuns;
    const double scatter =
        std::sqrt((sum2[i] - kRuns * mean * mean) / (kRuns - 1));
    std::printf(
        "  parameter %zu: observed scatter %.4g, mean reported sigma %.4g, "
        "ratio %.3f, bias %.2g sigma\n",
        i, scatter, reported[i], scatter / reported[i], mean / reported[i]);
    EXPECT_NEAR(scatter / reported[i], 1.0, 0.2) << "parameter " << i;
  }
  // 1600 interval trials (correlated within a run): 90-99 % as the issue asks.
  const double coverage = static_cast<double>(covered) / trials;
  std::printf("  95 %% interval coverage: %.3f over %d trials\n", coverage,
              trials);
  EXPECT_GE(coverage, 0.90);
  EXPECT_LE(coverage, 0.99);
}

}  // namespace
}  // namespace flightid

namespace flightid {
namespace {

// RunMonteCarlo (what `flightid montecarlo` prints) on the bundled NT-33A
// experiment: 100 refits. A sample standard deviation of 100 runs has a
// relative standard error of 1/sqrt(2 x 99) = 7 %: the ratio band is 4 of
// those; coverage as in the test above.
TEST(MonteCarlo, RunMonteCarloOnTheBundledExperiment) {
  const Experiment e = LoadExperiment(testing::SourcePath(
      "datasets/experiments/nt33a-longitudinal/experiment.yaml"));
  const OutputErrorOptions options = OutputErrorOptionsFromExperiment(e);
  const OutputErrorSummary fit = EstimateOutputError(e, options);
  ASSERT_TRUE(fit.converged);
  const MonteCarloSummary mc = RunMonteCarlo(e, options, fit, 100, 7);
  EXPECT_EQ(mc.converged_runs, 100);
  ASSERT_EQ(mc.parameters.size(), 10u);
  for (const auto& p : mc.parameters) {
    EXPECT_NEAR(p.scatter / p.mean_sigma, 1.0, 0.28) << p.name;
  }
  EXPECT_GE(mc.coverage, 0.90);
  EXPECT_LE(mc.coverage, 0.99);
}

}  // namespace
}  // namespace flightid

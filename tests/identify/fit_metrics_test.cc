#include "flightid/identify/fit_metrics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "flightid/io/model_file.h"
#include "test_util.h"

namespace flightid {
namespace {

Experiment OneSegment(const Eigen::MatrixXd& measured,
                      const Eigen::MatrixXd& inputs) {
  Experiment e;
  e.model = std::make_shared<const CompiledModel>(io::ReadModelFile(
      testing::SourcePath("datasets/models/short_period_bias.yaml")));
  Segment s;
  s.name = "s";
  s.measured = measured;
  s.inputs = inputs;
  e.segments.push_back(s);
  return e;
}

TEST(FitMetrics, DefinitionsOnKnownSignals) {
  const int n = 2000;
  std::mt19937 rng(testing::Seed());
  std::normal_distribution<double> normal;
  Eigen::MatrixXd u(n, 1), z(n, 2), y(n, 2);
  for (int k = 0; k < n; ++k) {
    u(k, 0) = std::sin(0.05 * k) + 0.3 * normal(rng);
    y(k, 0) = std::cos(0.01 * k);
    y(k, 1) = y(k, 0);
    z(k, 0) = y(k, 0) + 0.01 * normal(rng);  // white residual
    z(k, 1) = y(k, 1) + 0.5 * u(k, 0);       // residual = an input's effect
  }
  const Experiment e = OneSegment(z, u);
  const auto f = ComputeFitMetrics(e, {y}, {"a", "b"}, {"rad", "rad"});
  ASSERT_EQ(f.size(), 2u);
  EXPECT_NEAR(f[0].rms, 0.01, 0.01 * 4 / std::sqrt(2.0 * n));
  EXPECT_NEAR(f[0].theil,
              f[0].rms / (std::sqrt(z.col(0).squaredNorm() / n) +
                          std::sqrt(y.col(0).squaredNorm() / n)),
              1e-15);
  EXPECT_GT(f[0].r_squared, 0.999);
  EXPECT_LT(f[0].whiteness_outside, 0.12);
  EXPECT_LT(f[0].max_input_correlation, 2.5 * f[0].correlation_bound);
  EXPECT_NEAR(f[0].correlation_bound, 2 / std::sqrt(2000.0), 1e-15);
  EXPECT_GT(f[1].max_input_correlation, 0.99);  // the residual is the input
  EXPECT_EQ(f[1].most_correlated_input, "de");
  EXPECT_GT(f[1].whiteness_outside, 0.9);  // and strongly colored
}

}  // namespace
}  // namespace flightid

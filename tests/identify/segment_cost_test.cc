#include "flightid/identify/cost_functions/segment_cost.h"

#include <ceres/gradient_checker.h>
#include <gtest/gtest.h>

#include "synthetic.h"

namespace flightid {
namespace {

// A short-period flight and the shared problem with all eight parameters free.
struct ShortPeriod {
  ShortPeriod(double noise, double duration) {
    options.model_file = "datasets/models/short_period_bias.yaml";
    options.truth = {-0.009, -0.48, 0.10, 0.68, 0.48, -4.9, -2.0, -7.2};
    options.noise_sigma = {noise, 2 * noise};
    options.duration_s = duration;
    experiment = testing::MakeSyntheticExperiment(options);
    shared.model = experiment.model.get();
    shared.outputs = experiment.fit_outputs;
    shared.parameter_values = options.truth;
    for (int i = 0; i < 8; ++i) shared.free_parameters.push_back(i);
  }
  testing::SyntheticOptions options;
  Experiment experiment;
  SharedProblem shared;
};

// ceres::GradientChecker compares the Jet Jacobians with central differences on
// every block: shared parameters, initial states and biases, and the noise
// weighting.
TEST(SegmentCost, JacobiansAgreeWithFiniteDifferences) {
  const ShortPeriod sp(0.0015, 6.0);
  const Experiment& e = sp.experiment;
  const SharedProblem& shared = sp.shared;
  const testing::SyntheticOptions& o = sp.options;
  SegmentLayout layout;
  layout.free_states = {0, 1};
  layout.bias_outputs = {1};
  const SegmentCost cost(&shared, &e.segments[0], layout);
  std::vector<double> theta = o.truth, local = {0.01, -0.02, 0.001};
  std::vector<double*> blocks = {theta.data(), local.data()};
  ceres::NumericDiffOptions numeric;
  ceres::GradientChecker::ProbeResults results;
  const ceres::GradientChecker checker(
      &cost, static_cast<const std::vector<const ceres::Manifold*>*>(nullptr),
      numeric);
  EXPECT_TRUE(checker.Probe(blocks.data(), 1e-6, &results))
      << results.error_log;

  auto weights = std::make_shared<std::vector<double>>(
      std::vector<double>{1.0 / 0.0015, 1.0 / 0.003});
  const SegmentCost weighted(&shared, &e.segments[0], layout, weights);
  const ceres::GradientChecker weighted_checker(
      &weighted,
      static_cast<const std::vector<const ceres::Manifold*>*>(nullptr),
      numeric);
  EXPECT_TRUE(weighted_checker.Probe(blocks.data(), 1e-6, &results))
      << results.error_log;

  const PriorCost prior(8, 3, 0.5, 0.1);
  const ceres::GradientChecker prior_checker(
      &prior, static_cast<const std::vector<const ceres::Manifold*>*>(nullptr),
      numeric);
  EXPECT_TRUE(prior_checker.Probe(blocks.data(), 1e-8, &results))
      << results.error_log;
}

// Over 32 unknowns the Jacobian is built in chunks of 32; it must equal the
// one-pass result.
TEST(SegmentCost, ChunkedJacobianMatches) {
  const ShortPeriod sp(0.0, 2.0);
  const Experiment& e = sp.experiment;
  const SharedProblem& shared = sp.shared;
  const testing::SyntheticOptions& o = sp.options;
  SegmentLayout layout;
  layout.free_states = {0, 1};
  // 26 biases on the same output make 36 unknowns: two chunks.
  for (int i = 0; i < 26; ++i) layout.bias_outputs.push_back(i % 2);
  const SegmentCost cost(&shared, &e.segments[0], layout);
  std::vector<double> theta = o.truth, local(28, 0.001);
  std::vector<double*> blocks = {theta.data(), local.data()};
  ceres::GradientChecker::ProbeResults results;
  const ceres::GradientChecker checker(
      &cost, static_cast<const std::vector<const ceres::Manifold*>*>(nullptr),
      ceres::NumericDiffOptions());
  EXPECT_TRUE(checker.Probe(blocks.data(), 1e-6, &results))
      << results.error_log;
}

}  // namespace
}  // namespace flightid

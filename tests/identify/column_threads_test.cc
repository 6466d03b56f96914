// Whole fits on one and on two threads give the same iterations, estimates
// and sigmas to the bit: one segment, whose sensitivities are two half-width
// simulations at once (SegmentCost::set_column_threads; the row-level tests
// are in segment_cost_test.cc), for output error and filter error; and two
// segments, whose sums, trial costs and residuals are formed in parallel
// (OutputErrorProblem's evaluation callback) and combined in order.
#include <gtest/gtest.h>

#include "flightid/core/parallel_for.h"
#include "flightid/identify/filter_error.h"
#include "flightid/identify/output_error.h"
#include "same_fit.h"
#include "synthetic.h"
#include "test_util.h"

namespace flightid {
namespace {

// `estimate(e, options)` with options.solver.num_threads 1 and 2.
template <typename Options, typename Estimate>
void ExpectTheSameOnTwoThreads(const char* experiment, Estimate&& estimate) {
  const Experiment e = LoadExperiment(testing::SourcePath(experiment));
  ASSERT_EQ(e.segments.size(), 1u) << experiment;
  Options one = Options::From(e.spec.fit, e), two = one;
  one.solver.num_threads = 1;
  two.solver.num_threads = 2;
  const FitSummary a = estimate(e, one);
  ASSERT_TRUE(a.converged()) << experiment << ": " << a.message;
  testing::ExpectSameFit(a, estimate(e, two));
}

TEST(ColumnThreads, OneSegmentFitsAreTheSameOnTwoThreads) {
  if (PoolWorkers() == 0) GTEST_SKIP() << "one hardware thread";
  // Output error: the bundled NT-33A longitudinal 3211 flight (10
  // derivatives and the initial states).
  ExpectTheSameOnTwoThreads<OutputErrorOptions>(
      "datasets/experiments/nt33a-longitudinal/experiment.yaml",
      [](const Experiment& e, const OutputErrorOptions& o) {
        return EstimateOutputError(e, o);
      });
  // Filter error: the flight in turbulence with its gust states.
  ExpectTheSameOnTwoThreads<FilterErrorOptions>(
      "datasets/experiments/nt33a-longitudinal-turbulence/experiment.yaml",
      [](const Experiment& e, const FilterErrorOptions& o) {
        return EstimateFilterError(e, o);
      });
}

TEST(ColumnThreads, TwoSegmentFitsAreTheSameOnTwoThreads) {
  if (PoolWorkers() == 0) GTEST_SKIP() << "one hardware thread";
  testing::SyntheticOptions o;
  o.model_file = "datasets/models/short_period_bias.yaml";
  o.truth = {-0.009, -0.48, 0.10, 0.68, 0.48, -4.9, -2.0, -7.2};
  for (double v : o.truth) o.start.push_back(1.2 * v);
  o.noise_sigma = {0.0015, 0.003};
  o.segments = 2;
  o.duration_s = 12.0;
  o.estimate_initial_state = true;
  const Experiment e = testing::MakeSyntheticExperiment(o);
  ASSERT_EQ(e.segments.size(), 2u);
  OutputErrorOptions one, two;
  two.solver.num_threads = 2;
  const FitSummary a = EstimateOutputError(e, one);
  ASSERT_TRUE(a.converged()) << a.message;
  testing::ExpectSameFit(a, EstimateOutputError(e, two));
}

}  // namespace
}  // namespace flightid

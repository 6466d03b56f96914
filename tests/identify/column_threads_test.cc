// Whole fits of one segment on one and on two threads (the segment's
// sensitivities as two half-width simulations at once,
// SegmentCost::set_column_threads; the row-level tests are in
// segment_cost_test.cc): output error and filter error give the same
// iterations, estimates and sigmas to the bit.
#include <gtest/gtest.h>

#include "flightid/core/parallel_for.h"
#include "flightid/identify/filter_error.h"
#include "flightid/identify/output_error.h"
#include "same_fit.h"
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

}  // namespace
}  // namespace flightid

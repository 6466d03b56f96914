// One segment's sensitivities on two threads (SegmentCost::set_column_threads,
// SplitRows in flightid/identify/cost_functions/sample_rows.h): two
// half-width Jet simulations give the rows one full-width simulation gives,
// to the bit (Jet arithmetic is elementwise in the derivatives), for the
// plain simulation, an output shift and a restarted one; a failing
// simulation fails on either path; and whole fits of one segment, output
// error and filter error, give byte-identical estimates and sigmas on one and
// on two threads.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <vector>

#include "flightid/core/parallel_for.h"
#include "flightid/identify/cost_functions/segment_cost.h"
#include "flightid/identify/filter_error.h"
#include "flightid/identify/output_error.h"
#include "flightid/io/experiment_file.h"
#include "synthetic.h"
#include "test_util.h"

namespace flightid {
namespace {

// A short-period flight with its eight parameters shared.
struct ShortPeriod {
  ShortPeriod() {
    options.model_file = "datasets/models/short_period_bias.yaml";
    options.truth = {-0.009, -0.48, 0.10, 0.68, 0.48, -4.9, -2.0, -7.2};
    options.noise_sigma = {0.0015, 0.003};
    options.duration_s = 8.0;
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

// Every row of cost.SimulateRows (residuals and the row-major Jacobian on all
// unknowns), on `threads` threads.
bool Rows(SegmentCost* cost,
          const std::vector<double>& theta,
          const std::vector<double>& local,
          int threads,
          int restart_interval,
          std::vector<double>* r,
          std::vector<double>* J) {
  cost->set_column_threads(threads);
  const int p = cost->num_unknowns(), m = cost->num_residuals();
  r->assign(static_cast<size_t>(m), std::numeric_limits<double>::quiet_NaN());
  J->assign(static_cast<size_t>(m) * static_cast<size_t>(p),
            std::numeric_limits<double>::quiet_NaN());
  BlockRows rows(cost->num_outputs(), p, 0, RowWeights{}, r->data(), J->data(),
                 nullptr);
  return cost->SimulateRows(theta.data(), local.data(), &rows,
                            restart_interval);
}

// memcmp: the same bits (NaN never equals itself under ==).
bool SameBits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() &&
         std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

void ExpectSameRows(SegmentCost* cost,
                    const std::vector<double>& theta,
                    const std::vector<double>& local,
                    int restart_interval) {
  std::vector<double> r1, J1, r2, J2;
  ASSERT_TRUE(Rows(cost, theta, local, 1, restart_interval, &r1, &J1));
  ASSERT_TRUE(Rows(cost, theta, local, 2, restart_interval, &r2, &J2));
  EXPECT_TRUE(SameBits(r1, r2));
  EXPECT_TRUE(SameBits(J1, J2));
  for (double v : J1) ASSERT_TRUE(std::isfinite(v));
}

TEST(ColumnThreads, TwoHalvesGiveTheRowsOfOneSimulation) {
  if (PoolWorkers() == 0) GTEST_SKIP() << "one hardware thread";
  ShortPeriod sp;
  SegmentLayout layout;
  layout.free_states = {0, 1};
  layout.bias_outputs = {0, 1};
  // 12 unknowns: two Jets of 6 instead of one of 12.
  SegmentCost cost(&sp.shared, &sp.experiment.segments[0], layout);
  ASSERT_EQ(cost.num_unknowns(), 12);
  std::vector<double> theta = sp.options.truth, local = {0.01, -0.02, 1e-3, 0};
  for (double& v : theta) v *= 1.1;
  ExpectSameRows(&cost, theta, local, 0);
  // Restarted from the measured states every second.
  ASSERT_TRUE(cost.HasMeasuredStates());
  ExpectSameRows(&cost, theta, local, 25);
}

TEST(ColumnThreads, AnOutputShift) {
  if (PoolWorkers() == 0) GTEST_SKIP() << "one hardware thread";
  ShortPeriod sp;
  ChannelShift shift;
  shift.channel = "y0";
  shift.input = false;
  shift.index = 0;
  sp.shared.shifts.push_back(shift);
  Segment& seg = sp.experiment.segments[0];
  seg.shift_sources.push_back(ShiftSource{
      std::make_shared<const Eigen::VectorXd>(seg.measured.col(0)), 0});
  SegmentLayout layout;
  layout.free_states = {0, 1};
  SegmentCost cost(&sp.shared, &seg, layout);
  ASSERT_EQ(cost.num_unknowns(), 11);  // halves of 6 and 5 columns
  std::vector<double> theta = sp.options.truth, local = {0.01, -0.02};
  theta.push_back(-1.34 * seg.dt);
  ExpectSameRows(&cost, theta, local, 0);
}

TEST(ColumnThreads, AFailingSimulationFailsOnBothPaths) {
  if (PoolWorkers() == 0) GTEST_SKIP() << "one hardware thread";
  ShortPeriod sp;
  SegmentLayout layout;
  layout.free_states = {0, 1};
  SegmentCost cost(&sp.shared, &sp.experiment.segments[0], layout);
  // A pitch damping of +1e150 1/s overflows within a few steps.
  std::vector<double> theta = sp.options.truth, local = {0.0, 0.0};
  theta[6] = 1e150;
  std::vector<double> r, J;
  EXPECT_FALSE(Rows(&cost, theta, local, 1, 0, &r, &J));
  EXPECT_FALSE(Rows(&cost, theta, local, 2, 0, &r, &J));
  // And the pool is free again afterwards.
  theta = sp.options.truth;
  ExpectSameRows(&cost, theta, local, 0);
}

// The estimates, both sigmas and the det R of every step of a fit.
std::vector<double> Numbers(const FitSummary& s) {
  std::vector<double> v;
  for (const auto& e : s.estimates) {
    v.push_back(e.value);
    v.push_back(e.standard_error);
    v.push_back(e.corrected_standard_error);
  }
  for (const auto& step : s.history) v.push_back(step.det_r);
  return v;
}

TEST(ColumnThreads, OneSegmentFitsAreTheSameOnTwoThreads) {
  if (PoolWorkers() == 0) GTEST_SKIP() << "one hardware thread";
  // Output error: the bundled NT-33A longitudinal 3211 flight (one
  // maneuver, 10 derivatives and the initial states).
  const Experiment e = LoadExperiment(testing::SourcePath(
      "datasets/experiments/nt33a-longitudinal/experiment.yaml"));
  ASSERT_EQ(e.segments.size(), 1u);
  OutputErrorOptions one = OutputErrorOptions::From(e.spec.fit, e);
  OutputErrorOptions two = one;
  one.solver.num_threads = 1;
  two.solver.num_threads = 2;
  const FitSummary a = EstimateOutputError(e, one),
                   b = EstimateOutputError(e, two);
  ASSERT_TRUE(a.converged()) << a.message;
  EXPECT_EQ(a.solver_iterations, b.solver_iterations);
  EXPECT_TRUE(SameBits(Numbers(a), Numbers(b)));
  // Filter error: the flight in turbulence with its gust states.
  const Experiment t = LoadExperiment(testing::SourcePath(
      "datasets/experiments/nt33a-longitudinal-turbulence/experiment.yaml"));
  ASSERT_EQ(t.segments.size(), 1u);
  FilterErrorOptions f1 = FilterErrorOptions::From(t.spec.fit, t);
  FilterErrorOptions f2 = f1;
  f1.solver.num_threads = 1;
  f2.solver.num_threads = 2;
  const FitSummary c = EstimateFilterError(t, f1),
                   d = EstimateFilterError(t, f2);
  ASSERT_TRUE(c.converged()) << c.message;
  EXPECT_EQ(c.solver_iterations, d.solver_iterations);
  EXPECT_TRUE(SameBits(Numbers(c), Numbers(d)));
}

}  // namespace
}  // namespace flightid

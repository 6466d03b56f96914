#include "flightid/identify/cost_functions/segment_cost.h"

#include <ceres/gradient_checker.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <memory>

#include "flightid/core/parallel_for.h"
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

// GradientChecker with central differences at `blocks`, to a relative 1e-6.
bool ProbeJacobians(const ceres::CostFunction& cost,
                    std::vector<double*> blocks,
                    ceres::GradientChecker::ProbeResults* results) {
  const ceres::GradientChecker checker(
      &cost, static_cast<const std::vector<const ceres::Manifold*>*>(nullptr),
      ceres::NumericDiffOptions());
  return checker.Probe(blocks.data(), 1e-6, results);
}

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
  ceres::GradientChecker::ProbeResults results;
  EXPECT_TRUE(ProbeJacobians(cost, {theta.data(), local.data()}, &results))
      << results.error_log;
}

// The short-period flight with an estimated shift on fitted output 0 (q, or
// whichever the model fits first): the shift is the shared unknown after the
// eight parameters, and the residual of that output compares the recorded
// sample with the simulated output at t_k + s (channel_shift.h).
struct ShiftedOutput : ShortPeriod {
  ShiftedOutput() : ShortPeriod(0.0015, 6.0) {
    ChannelShift shift;
    shift.channel = "y0";
    shift.input = false;
    shift.index = 0;
    shared.shifts.push_back(shift);
    Segment& seg = experiment.segments[0];
    seg.shift_sources.push_back(ShiftSource{
        std::make_shared<const Eigen::VectorXd>(seg.measured.col(0)), 0});
  }
};

// GradientChecker on [parameters, shift] and [initial states, bias] at shifts
// of -1.34 and +2.28 samples (dt = 0.04 s; the spline's fractional part away
// from the whole samples, where it is C1 only): d r / d shift through the
// spline's weights, and d r / d theta through the Jets of the simulated
// samples the spline combines. The residuals of the two evaluations (doubles
// and Jets) must agree to rounding.
TEST(SegmentCost, OutputShiftJacobianAgreesWithFiniteDifferences) {
  const ShiftedOutput sp;
  const double dt = sp.experiment.segments[0].dt;
  ASSERT_DOUBLE_EQ(dt, 0.04);
  SegmentLayout layout;
  layout.free_states = {0, 1};
  layout.bias_outputs = {1};
  auto weights = std::make_shared<std::vector<double>>(
      std::vector<double>{1.0 / 0.0015, 1.0 / 0.003});
  const SegmentCost cost(&sp.shared, &sp.experiment.segments[0], layout,
                         weights);
  for (const double samples : {-1.34, 2.28}) {
    std::vector<double> theta = sp.options.truth, local = {0.01, -0.02, 0.001};
    theta.push_back(samples * dt);
    std::vector<double*> blocks = {theta.data(), local.data()};
    ceres::GradientChecker::ProbeResults results;
    EXPECT_TRUE(ProbeJacobians(cost, blocks, &results))
        << samples << " samples: " << results.error_log;
    // The shift's column is not zero: the output moves.
    double shift_column = 0;
    for (int i = 0; i < cost.num_residuals(); ++i)
      shift_column += std::abs(results.jacobians[0](i, 8));
    EXPECT_GT(shift_column, 0.0) << samples;
    const int m = cost.num_residuals();
    Eigen::VectorXd with_doubles(m), with_jets(m);
    Eigen::MatrixXd Jt(m, 9), Jl(m, 3);
    ASSERT_TRUE(cost.Evaluate(blocks.data(), with_doubles.data(), nullptr));
    double* jacobians[2] = {Jt.data(), Jl.data()};
    ASSERT_TRUE(cost.Evaluate(blocks.data(), with_jets.data(), jacobians));
    EXPECT_LT((with_doubles - with_jets).norm(), 1e-12 * with_doubles.norm())
        << samples;
  }
}

// CompressedSegmentCost's Jacobian is that of the Gauss-Newton model, not the
// derivative of its residuals (segment_cost.h), so GradientChecker does not
// apply; what must hold is the algebra: with (r, J) the weighted residuals
// and Jacobian of SegmentCost (which GradientChecker verifies above) and
// (c, R) the compressed ones, |c|^2 = |r|^2, R^T R = J^T J and R^T c = J^T r.
// Checked with output and robust sample weights, and past 32 unknowns (the
// chunked path), where repeated biases make J^T J singular, and with the
// output-combined sums of short segments (combine_outputs).
void ExpectSameModel(const SegmentCost& full,
                     int unknowns,
                     std::vector<double*> blocks,
                     bool combine_outputs = false) {
  const CompressedSegmentCost compressed(&full, combine_outputs);
  const int m = full.num_residuals(), k = full.num_shared(), nl = unknowns - k;
  using RowMajor =
      Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  RowMajor Jt(m, k), Jl(m, nl), Ct(unknowns + 1, k), Cl(unknowns + 1, nl);
  Eigen::VectorXd r(m), c(unknowns + 1), c_cost_only(unknowns + 1);
  double* jf[2] = {Jt.data(), Jl.data()};
  double* jc[2] = {Ct.data(), Cl.data()};
  ASSERT_TRUE(full.Evaluate(blocks.data(), r.data(), jf));
  ASSERT_TRUE(compressed.Evaluate(blocks.data(), c_cost_only.data(), nullptr));
  ASSERT_TRUE(compressed.Evaluate(blocks.data(), c.data(), jc));
  Eigen::MatrixXd J(m, unknowns), C(unknowns + 1, unknowns);
  J << Jt, Jl;
  C << Ct, Cl;
  const double rr = r.squaredNorm();
  EXPECT_NEAR(c.squaredNorm(), rr, 1e-12 * rr);
  EXPECT_NEAR(c_cost_only.squaredNorm(), rr, 1e-12 * rr);
  const Eigen::MatrixXd JtJ = J.transpose() * J;
  EXPECT_LT((C.transpose() * C - JtJ).norm(), 1e-10 * JtJ.norm());
  const Eigen::VectorXd Jtr = J.transpose() * r;
  EXPECT_LT((C.transpose() * c - Jtr).norm(), 1e-10 * J.norm() * r.norm());
  // The same point again (served from the cached sums) gives the same cost.
  Eigen::VectorXd again(unknowns + 1);
  ASSERT_TRUE(compressed.Evaluate(blocks.data(), again.data(), nullptr));
  EXPECT_NEAR(again.squaredNorm(), rr, 1e-12 * rr);
}

TEST(CompressedSegmentCost, SameCostGradientAndGaussNewtonModel) {
  const ShortPeriod sp(0.0015, 6.0);
  const Experiment& e = sp.experiment;
  auto weights = std::make_shared<std::vector<double>>(
      std::vector<double>{1.0 / 0.0015, 1.0 / 0.003});
  SegmentLayout layout;
  layout.free_states = {0, 1};
  layout.bias_outputs = {1};
  SegmentCost cost(&sp.shared, &e.segments[0], layout, weights);
  auto sample = std::make_shared<std::vector<double>>(
      static_cast<size_t>(cost.num_residuals()));
  for (size_t i = 0; i < sample->size(); ++i)
    (*sample)[i] = 0.5 + static_cast<double>(i % 7) / 6.0;
  cost.set_sample_weights(sample);
  std::vector<double> theta = sp.options.truth, local = {0.01, -0.02, 0.001};
  for (double& v : theta) v *= 1.1;  // away from the truth: r not small
  ExpectSameModel(cost, 11, {theta.data(), local.data()});
  ExpectSameModel(cost, 11, {theta.data(), local.data()}, true);
  // Other output weights (as after a noise relaxation): the combined sums
  // carry them.
  (*weights)[0] *= 3.0;
  ExpectSameModel(cost, 11, {theta.data(), local.data()}, true);
}

// The same algebra with an estimated output shift (its rows follow the
// simulation by a few samples), at -1.34 samples.
TEST(CompressedSegmentCost, SameModelWithAnOutputShift) {
  const ShiftedOutput sp;
  SegmentLayout layout;
  layout.free_states = {0, 1};
  layout.bias_outputs = {1};
  const SegmentCost cost(&sp.shared, &sp.experiment.segments[0], layout);
  std::vector<double> theta = sp.options.truth, local = {0.01, -0.02, 0.001};
  for (double& v : theta) v *= 1.1;
  theta.push_back(-1.34 * sp.experiment.segments[0].dt);
  ExpectSameModel(cost, 12, {theta.data(), local.data()});
  ExpectSameModel(cost, 12, {theta.data(), local.data()}, true);
}

TEST(CompressedSegmentCost, ChunkedAndSingular) {
  const ShortPeriod sp(0.001, 2.0);
  const Experiment& e = sp.experiment;
  SegmentLayout layout;
  layout.free_states = {0, 1};
  for (int i = 0; i < 26; ++i) layout.bias_outputs.push_back(i % 2);
  const SegmentCost cost(&sp.shared, &e.segments[0], layout);
  std::vector<double> theta = sp.options.truth, local(28, 0.001);
  for (double& v : theta) v *= 0.9;
  ExpectSameModel(cost, 36, {theta.data(), local.data()});
}

// The simulation restarted from the measured states (SimulateRows and
// WeightedResiduals with a restart interval, the start phase of output
// error): its Jacobian against central differences of its own residuals, on
// the shared parameters and the local block (whose initial states act only
// until the first restart); and at every restart sample the residual of a
// state measured by its own output is zero, since the restart puts the
// measured value there.
class RestartedCost : public ceres::CostFunction {
 public:
  RestartedCost(const SegmentCost& cost, int interval)
      : cost_(cost), interval_(interval) {
    set_num_residuals(cost.num_residuals());
    *mutable_parameter_block_sizes() = cost.parameter_block_sizes();
  }
  bool Evaluate(double const* const* parameters,
                double* residuals,
                double** jacobians) const override {
    const double* theta = parameters[0];
    const double* local = cost_.Local(parameters);
    if (!jacobians)
      return cost_.WeightedResiduals(theta, local, residuals, true, interval_);
    struct Rows : SampleRows {
      int ny, k, nl;
      double *r, *jt, *jl;
      void Sample(int sample,
                  int c0,
                  int c1,
                  const double* residual,
                  const double* derivatives) override {
        for (int j = 0; j < ny; ++j) {
          const int row = sample * ny + j;
          if (residual) r[row] = residual[j];
          for (int c = c0; c < c1; ++c) {
            const double d = derivatives[j * (c1 - c0) + c - c0];
            if (c < k && jt) jt[row * k + c] = d;
            if (c >= k && jl) jl[row * nl + c - k] = d;
          }
        }
      }
    } rows;
    rows.ny = cost_.num_outputs(), rows.k = cost_.num_shared();
    rows.nl = cost_.num_unknowns() - rows.k;
    rows.r = residuals, rows.jt = jacobians[0];
    rows.jl = rows.nl > 0 ? jacobians[1] : nullptr;
    return cost_.SimulateRows(theta, local, &rows, interval_);
  }

 private:
  const SegmentCost& cost_;
  const int interval_;
};

TEST(SegmentCost, RestartedSimulation) {
  const ShortPeriod sp(0.0015, 6.0);
  const Experiment& e = sp.experiment;
  ASSERT_GT(e.segments[0].measured_states.rows(), 0);
  SegmentLayout layout;
  layout.free_states = {0, 1};
  const SegmentCost cost(&sp.shared, &e.segments[0], layout);
  EXPECT_TRUE(cost.HasMeasuredStates());
  const int interval = 25;  // 1 s at 25 Hz
  const RestartedCost restarted(cost, interval);
  std::vector<double> theta = sp.options.truth, local = {0.01, -0.02};
  for (double& v : theta) v *= 1.2;
  std::vector<double*> blocks = {theta.data(), local.data()};
  ceres::GradientChecker::ProbeResults results;
  const ceres::GradientChecker checker(
      &restarted,
      static_cast<const std::vector<const ceres::Manifold*>*>(nullptr),
      ceres::NumericDiffOptions());
  EXPECT_TRUE(checker.Probe(blocks.data(), 1e-6, &results))
      << results.error_log;
  std::vector<double> r(static_cast<size_t>(cost.num_residuals())),
      plain(r.size());
  ASSERT_TRUE(cost.WeightedResiduals(theta.data(), local.data(), r.data(),
                                     false, interval));
  ASSERT_TRUE(
      cost.WeightedResiduals(theta.data(), local.data(), plain.data(), false));
  // The outputs alpha, q are the states alpha, q (synthetic.h: a state is
  // measured by the output of its name).
  for (int k = interval; k < e.segments[0].samples(); k += interval) {
    EXPECT_EQ(r[static_cast<size_t>(2 * k)], 0.0) << k;
    EXPECT_EQ(r[static_cast<size_t>(2 * k + 1)], 0.0) << k;
  }
  // Before the first restart the two simulations are the same.
  for (int q = 0; q < 2 * interval; ++q)
    EXPECT_EQ(r[static_cast<size_t>(q)], plain[static_cast<size_t>(q)]);
}

// One segment's sensitivities on two threads (set_column_threads, SplitRows in
// sample_rows.h): two half-width Jet simulations give the rows one full-width
// simulation gives, to the bit (Jet arithmetic is elementwise in the
// derivatives), for the plain simulation, an output shift and a restarted
// one; a failing simulation fails on either path.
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

TEST(SegmentCost, TwoThreadsGiveTheRowsOfOneSimulation) {
  if (PoolWorkers() == 0) GTEST_SKIP() << "one hardware thread";
  ShortPeriod sp(0.0015, 8.0);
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

TEST(SegmentCost, TwoThreadsWithAnOutputShift) {
  if (PoolWorkers() == 0) GTEST_SKIP() << "one hardware thread";
  ShiftedOutput sp;
  SegmentLayout layout;
  layout.free_states = {0, 1};
  const Segment& seg = sp.experiment.segments[0];
  SegmentCost cost(&sp.shared, &seg, layout);
  ASSERT_EQ(cost.num_unknowns(), 11);  // halves of 6 and 5 columns
  std::vector<double> theta = sp.options.truth, local = {0.01, -0.02};
  theta.push_back(-1.34 * seg.dt);
  ExpectSameRows(&cost, theta, local, 0);
}

TEST(SegmentCost, AFailingSimulationFailsOnOneAndTwoThreads) {
  if (PoolWorkers() == 0) GTEST_SKIP() << "one hardware thread";
  ShortPeriod sp(0.0015, 8.0);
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

}  // namespace
}  // namespace flightid

#include "flightid/frequency/recursive_fourier.h"

#include <gtest/gtest.h>

#include <cstdio>

#include "flightid/core/error.h"
#include "synthetic.h"
#include "test_util.h"

namespace flightid {
namespace {

// The frequency set of the tests: 0.1 .. 1.5 Hz in 20 steps (Morelli 2000
// used 0.1 .. 1.5 Hz at 0.04 Hz for the short period; 20 keep the benchmark's
// size).
Eigen::VectorXd Frequencies() {
  return Eigen::VectorXd::LinSpaced(20, 2 * M_PI * 0.1, 2 * M_PI * 1.5);
}

struct Flight {
  static constexpr double kDt = 0.02;
  testing::SimulatedRecord r;
  Eigen::MatrixXd measured_states;
  explicit Flight(Eigen::Index n, double noise = 0.0) {
    const testing::Multisine input;
    r = testing::SimulateRk4(
        testing::ShortPeriod(testing::ShortPeriodTruth()),
        [&](double t) { return Eigen::VectorXd::Constant(1, input(t)); }, kDt,
        n);
    measured_states =
        r.states + testing::WhiteNoise(n, Eigen::VectorXd::Constant(2, noise),
                                       testing::Seed());
  }
};

RealTimeFrequencyRegressionOptions Options(FourierRule rule) {
  RealTimeFrequencyRegressionOptions o;
  o.frequencies_rad_per_s = Frequencies();
  o.sample_period_s = Flight::kDt;
  o.num_states = 2;
  o.num_inputs = 1;
  o.rule = rule;
  return o;
}

// The recursion's sums against the batch transform (Euler rule) after 1, 777
// and 3000 samples, across the re-anchoring of the phasors every 1024: the
// same sums to rounding.
TEST(RecursiveFourierTransform, EqualsTheBatchTransform) {
  const Flight f(3000);
  RecursiveFourierTransform rft(Frequencies(), Flight::kDt, 2);
  for (Eigen::Index k = 0; k < 3000; ++k) {
    const Eigen::Vector2d x = f.r.states.row(k).transpose();
    rft.Update(x.data());
    if (k == 0 || k == 776 || k == 2999) {
      const Eigen::MatrixXcd batch = FiniteFourierTransform(
          f.r.states.topRows(k + 1), Flight::kDt, Frequencies());
      EXPECT_LE((rft.transforms() - batch).cwiseAbs().maxCoeff(),
                1e-12 * batch.cwiseAbs().maxCoeff() + 1e-300)
          << "after " << k + 1 << " samples";
    }
  }
  EXPECT_EQ(rft.samples(), 3000);
}

// With measurement noise on the states (1e-3 rad, rad/s): the real-time
// estimates at the end of the record equal the batch frequency-domain
// estimate on the same record and rule, within 1 % of each parameter and of
// its standard error (they are the same computation, so in fact to rounding).
// The record stops at 10 s, mid-maneuver; the end terms are on.
TEST(RealTimeFrequencyRegression, EqualsTheBatchEstimateAtTheEnd) {
  const Eigen::Index n = 501;
  const Flight f(n, 1e-3);
  for (FourierRule rule : {FourierRule::kEuler, FourierRule::kTrapezoidal}) {
    RealTimeFrequencyRegression rt(Options(rule));
    for (Eigen::Index k = 0; k < n; ++k) {
      const Eigen::Vector2d x = f.measured_states.row(k).transpose();
      rt.Update(x.data(), f.r.inputs.row(k).data());
    }
    StateEquationRegressionOptions batch_options;
    batch_options.transform.rule = rule;
    const StateEquationEstimate batch =
        EstimateStateEquations(f.measured_states, f.r.inputs, Flight::kDt,
                               Frequencies(), batch_options);
    const std::vector<FrequencyRegressionSummary> now = rt.SolveAll();
    for (int i = 0; i < 2; ++i) {
      const FrequencyRegressionSummary& b =
          batch.equations[static_cast<size_t>(i)];
      for (int p = 0; p < 3; ++p) {
        EXPECT_NEAR(now[i].estimates[p], b.estimates[p],
                    0.01 * std::abs(b.estimates[p]));
        EXPECT_NEAR(now[i].standard_errors[p], b.standard_errors[p],
                    0.01 * b.standard_errors[p]);
        EXPECT_NEAR(now[i].estimates[p], b.estimates[p],
                    1e-9 * std::abs(b.estimates[p]));
      }
    }
    std::printf("  %s: %s\n", ToString(rule).c_str(),
                now[1].BriefReport().c_str());
  }
}

// Noise-free: as the record grows the estimates converge on the truth. At
// 10 s (mid-maneuver) the trapezoidal rule with end terms is within 1 % of
// every parameter, and closer than at 5 s (measured: 1.7 % at 5 s, 0.09 % at
// 10 s; what remains is the rule's dt^2/12 [f'] term, fourier_transform.h,
// against the information of a short record). The Euler rule, whose dt/2
// end terms enter j w X, is printed for comparison (5.2 % and 1.9 %).
TEST(RealTimeFrequencyRegression, ConvergesOnTheTruthMidManeuver) {
  const Eigen::Index n = 501;
  const Flight f(n);
  const Eigen::VectorXd truth = testing::ShortPeriodTruth();
  RealTimeFrequencyRegression trapezoidal(Options(FourierRule::kTrapezoidal));
  RealTimeFrequencyRegression euler(Options(FourierRule::kEuler));
  double at_half = 0;
  for (Eigen::Index k = 0; k < n; ++k) {
    const Eigen::Vector2d x = f.r.states.row(k).transpose();
    trapezoidal.Update(x.data(), f.r.inputs.row(k).data());
    euler.Update(x.data(), f.r.inputs.row(k).data());
    if (k == 250 || k == n - 1) {
      double worst = 0, worst_euler = 0;
      for (int i = 0; i < 2; ++i) {
        const FrequencyRegressionSummary a = trapezoidal.Solve(i),
                                         b = euler.Solve(i);
        // Equation i: [A(i, 0), A(i, 1), B(i, 0)].
        const double expected[3] = {truth[2 * i], truth[2 * i + 1],
                                    truth[4 + i]};
        for (int p = 0; p < 3; ++p) {
          worst = std::max(worst, std::abs(a.estimates[p] / expected[p] - 1));
          worst_euler =
              std::max(worst_euler, std::abs(b.estimates[p] / expected[p] - 1));
        }
      }
      std::printf(
          "  after %.1f s: worst relative error %.2e (trapezoidal), %.2e "
          "(Euler)\n",
          k * Flight::kDt, worst, worst_euler);
      if (k == 250) {
        at_half = worst;
      } else {
        EXPECT_LT(worst, 0.01);
        EXPECT_LT(worst, at_half);
      }
    }
  }
}

TEST(RealTimeFrequencyRegression, ChecksItsOptions) {
  RealTimeFrequencyRegressionOptions o = Options(FourierRule::kCubic);
  std::string why;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("rule"), std::string::npos);
  o = Options(FourierRule::kEuler);
  o.regressors = {{0, 1, 2}, {0, 5}};
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(testing::MessageOf<InputError>([&] {
              RealTimeFrequencyRegression bad(o);
            }).find("out of range"),
            std::string::npos);
  const RealTimeFrequencyRegression empty(Options(FourierRule::kEuler));
  EXPECT_NE(testing::MessageOf<InputError>([&] {
              empty.Solve(0);
            }).find("no samples"),
            std::string::npos);
}

}  // namespace
}  // namespace flightid

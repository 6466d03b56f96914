// Time shifts as unknowns (flightid/identify/channel_shift.h): the
// Catmull-Rom interpolation and its exact Jet derivative, and a planted input
// delay recovered by output error.
#include "flightid/identify/channel_shift.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "flightid/pipeline/fit_pipeline.h"
#include "test_util.h"

namespace flightid {
namespace {

std::vector<double> Samples() {
  std::vector<double> y;
  for (int k = 0; k < 12; ++k) y.push_back(std::sin(0.4 * k) + 0.1 * k);
  return y;
}

TEST(ChannelShift, CatmullRomPassesThroughTheSamplesAndHoldsAtTheEnds) {
  const std::vector<double> y = Samples();
  const int n = static_cast<int>(y.size());
  for (int k = 0; k < n; ++k) {
    // At whole samples the cubic is y_n + 0: the sample itself, exactly.
    EXPECT_EQ(CatmullRom(y.data(), n, static_cast<double>(k)), y[k]) << k;
  }
  EXPECT_EQ(CatmullRom(y.data(), n, -2.5), y.front());
  EXPECT_EQ(CatmullRom(y.data(), n, n + 3.0), y.back());
  // A cubic reproduces a straight line exactly (the Catmull-Rom tangents of
  // a line are its slope): y = 2 + 3 x at x = 4.25 is 14.75 up to rounding.
  std::vector<double> line;
  for (int k = 0; k < 8; ++k) line.push_back(2.0 + 3.0 * k);
  EXPECT_NEAR(CatmullRom(line.data(), 8, 4.25), 14.75, 1e-13);
}

TEST(ChannelShift, JetDerivativeIsTheSlopeOfTheSpline) {
  const std::vector<double> y = Samples();
  const int n = static_cast<int>(y.size());
  using J = ceres::Jet<double, 1>;
  for (double x : {1.3, 4.0 + 1e-3, 6.77, 9.5}) {
    J position(x, 0);
    const J value = CatmullRom(y.data(), n, position);
    EXPECT_EQ(value.a, CatmullRom(y.data(), n, x));
    // Central difference, h = 1e-5: truncation h^2/6 |y'''| < 1e-10 for this
    // smooth record, rounding ~1e-16/h = 1e-11; 1e-8 bounds both.
    const double h = 1e-5;
    const double slope =
        (CatmullRom(y.data(), n, x + h) - CatmullRom(y.data(), n, x - h)) /
        (2 * h);
    EXPECT_NEAR(value.v[0], slope, 1e-8) << "at " << x;
  }
  // ShiftedSample: position o + k - s/dt, so d/ds = -(dy/dx)/dt.
  ShiftSource source;
  source.samples = std::make_shared<const Eigen::VectorXd>(
      Eigen::Map<const Eigen::VectorXd>(y.data(), n));
  source.offset = 2;
  const double dt = 0.04;
  const J s(0.013, 0);
  const J z = ShiftedSample(source, 3, dt, s);
  const J x(2 + 3 - 0.013 / dt, 0);
  EXPECT_NEAR(z.a, CatmullRom(y.data(), n, x).a, 1e-15);
  EXPECT_NEAR(z.v[0], -CatmullRom(y.data(), n, x).v[0] / dt,
              1e-12 * std::abs(z.v[0]));
}

// The NT-33A elevator multisine recorded with a 60 ms lag on the elevator
// channel (datasets/flights/nt33a-multisine-elevator-delay, maneuver.yaml:
// delay 0.06): shift_de estimated with the derivatives must be -0.06 s
// within 3 of its Cramer-Rao sigmas (the convention of channel_shift.h: a
// sensor lagging by tau is corrected by s = -tau), and the elevator
// derivative within 3 sigma of the truth of log.truth.csv.
TEST(ChannelShift, PlantedElevatorDelayIsRecoveredWithinThreeSigma) {
  const Experiment e = LoadExperiment(testing::SourcePath(
      "datasets/experiments/nt33a-multisine-elevator-delay/experiment.yaml"));
  ASSERT_EQ(e.shifts.size(), 1u);
  EXPECT_TRUE(e.shifts[0].input);
  FitPipelineOptions options;
  options.fit = e.spec.fit;
  options.threads = 1;
  const FitSummary fit = FitExperiment(e, options);
  ASSERT_TRUE(fit.converged()) << fit.message;
  const EstimatedParameter* shift = nullptr;
  for (const auto& est : fit.estimates) {
    if (est.kind == ParameterKind::kShift && est.name == "shift_de")
      shift = &est;
  }
  ASSERT_NE(shift, nullptr);
  ASSERT_TRUE(std::isfinite(shift->standard_error) &&
              shift->standard_error > 0);
  EXPECT_NEAR(shift->value, -0.06, 3 * shift->standard_error)
      << "sigma " << shift->standard_error;
  // The truth of the simulated flight (log.truth.csv).
  const struct {
    const char* name;
    double truth;
  } kTruth[] = {{"Mde", -4.19}, {"Mq", -0.694}, {"Zw", -0.936}};
  for (const auto& t : kTruth) {
    const EstimatedParameter* est = fit.Find(t.name);
    ASSERT_NE(est, nullptr) << t.name;
    EXPECT_NEAR(est->value, t.truth, 3 * est->standard_error) << t.name;
  }
}

}  // namespace
}  // namespace flightid

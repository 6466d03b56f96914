#include "flightid/trim/linear_trim.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>

#include "flightid/core/error.h"

namespace flightid {
namespace {

LinearCoefficientModel Model() {
  LinearCoefficientModel m;
  m.CLa = 5.1, m.alpha0 = -0.03, m.CLde = 0.4, m.Cm0 = 0.05, m.Cma = -0.6,
  m.Cmde = -1.3;
  m.xcg = 0.28;
  return m;
}

// The closed-form trim must satisfy both trim equations, and agree with a
// direct linear solve of [CLa CLde; Cma Cmde] [alpha; de] = [CL_trim + CLa
// alpha0; -Cm0].
TEST(LinearTrim, SatisfiesBothTrimEquations) {
  const LinearCoefficientModel m = Model();
  const double W = 50000.0, rho = 1.225, S = 30.0;
  for (double V : {60.0, 90.0, 150.0}) {
    const LinearTrimPoint t = LinearTrim(m, W, rho, S, V);
    EXPECT_NEAR(t.CL_trim, W / (0.5 * rho * V * V * S), 1e-14);
    EXPECT_NEAR(m.Cm0 + m.Cma * t.alpha + m.Cmde * t.elevator, 0.0, 1e-14);
    EXPECT_NEAR(m.CLa * (t.alpha - m.alpha0) + m.CLde * t.elevator, t.CL_trim,
                1e-13);
    Eigen::Matrix2d K;
    K << m.CLa, m.CLde, m.Cma, m.Cmde;
    const Eigen::Vector2d x = K.fullPivLu().solve(
        Eigen::Vector2d(t.CL_trim + m.CLa * m.alpha0, -m.Cm0));
    EXPECT_NEAR(t.alpha, x[0], 1e-13);
    EXPECT_NEAR(t.elevator, x[1], 1e-13);
  }
}

TEST(LinearTrim, CurveAgainstSpeedIsStatableStable) {
  // With a stable static margin, more speed needs less lift and the elevator
  // moves trailing edge down (de increases): d(de)/dV > 0 for Cma < 0.
  const auto curve =
      LinearTrimCurve(Model(), 50000.0, 1.225, 30.0, {60, 80, 100, 120});
  for (size_t i = 1; i < curve.size(); ++i) {
    EXPECT_LT(curve[i].CL_trim, curve[i - 1].CL_trim);
    EXPECT_GT(curve[i].elevator, curve[i - 1].elevator);
  }
}

TEST(StaticStability, NeutralPointAndMargin) {
  const StaticStability s = AnalyzeStaticStability(Model());
  EXPECT_DOUBLE_EQ(s.pitch_stiffness, -0.6);
  EXPECT_NEAR(s.static_margin, 0.6 / 5.1, 1e-15);
  EXPECT_NEAR(s.neutral_point, 0.28 + 0.6 / 5.1, 1e-15);
}

TEST(LinearTrim, ElevatorWithoutPitchAuthorityIsAnError) {
  LinearCoefficientModel m = Model();
  m.Cmde = m.Cma * m.CLde / m.CLa;  // Cma CLde - Cmde CLa = 0
  EXPECT_THROW(LinearTrim(m, 50000, 1.225, 30, 80), NumericalError);
}

}  // namespace
}  // namespace flightid

#include "flightid/modes/approximations.h"

#include <gtest/gtest.h>

#include <cmath>

namespace flightid {
namespace {

TEST(RootsOf2x2, PairAndRealRoots) {
  const auto pair = RootsOf2x2(0, 1, -4, -0.4);  // lambda^2 + 0.4 lambda + 4
  ASSERT_EQ(pair.size(), 1u);
  EXPECT_NEAR(pair[0].natural_frequency, 2.0, 1e-14);
  EXPECT_NEAR(pair[0].damping_ratio, 0.1, 1e-14);
  const auto reals = RootsOf2x2(-1, 0, 0, -3);
  ASSERT_EQ(reals.size(), 2u);
  EXPECT_NEAR(reals[0].eigenvalue.real(), -3.0, 1e-14);
  EXPECT_NEAR(reals[1].eigenvalue.real(), -1.0, 1e-14);
}

// The 2-state short period is the [alpha, q] block of the full stability-axis
// model when Zadot = Zq = 0 (the full model's E^-1 gives exactly the Madot Za/V
// coupling term).
TEST(LongitudinalApproximations, ShortPeriodIsTheAlphaQBlock) {
  LongitudinalStabilityDerivatives d;
  d.Za = -300, d.Ma = -8, d.Madot = -0.5, d.Mq = -1.2, d.Xu = -0.02,
  d.Zu = -0.1;
  FlightCondition fc;
  fc.airspeed = 150;
  const StateSpaceModel full = LongitudinalStabilityModel(fc, d);
  const auto approx = LongitudinalApproximations(fc, d);
  const auto block =
      RootsOf2x2(full.A(1, 1), full.A(1, 2), full.A(2, 1), full.A(2, 2));
  EXPECT_NEAR(approx[0].roots[0].natural_frequency, block[0].natural_frequency,
              1e-12);
  EXPECT_NEAR(approx[0].roots[0].damping_ratio, block[0].damping_ratio, 1e-12);
}

TEST(LongitudinalApproximations, StaticallyUnstableCrudeApproximationSaysSo) {
  LongitudinalStabilityDerivatives d;
  d.Za = -300, d.Ma = 2.0, d.Mq = -1.2;
  FlightCondition fc;
  fc.airspeed = 150;
  const auto approx = LongitudinalApproximations(fc, d);
  EXPECT_NE(approx[1].note.find("statically unstable"), std::string::npos);
  ASSERT_EQ(approx[1].roots.size(), 2u);
  EXPECT_GT(approx[1].roots[1].eigenvalue.real(), 0.0);
}

TEST(LateralApproximations, RollRootIsLp) {
  LateralPrimedDerivatives d;
  d.Lp = -2.5, d.Yv = -0.1, d.Nb = 1.0, d.Nr = -0.2;
  d.controls = {{"da", 0.0, 5.0, 0.1}};
  FlightCondition fc;
  fc.airspeed = 70;
  const StateSpaceModel full = LateralBodyPrimedModel(fc, d);
  const auto approx = LateralApproximations(fc, d, full);
  EXPECT_DOUBLE_EQ(approx[0].roots[0].eigenvalue.real(), -2.5);
  EXPECT_EQ(approx[0].note, "p_ss = 2 (rad/s)/rad of da");  // -Lda/Lp = 5/2.5
}

}  // namespace
}  // namespace flightid

#include "flightid/models/linear_models.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

namespace flightid {
namespace {

// An arbitrary but complete stability-axis set (SI), with Zadot, Zq, Madot and
// a climb angle, so that every term of the descriptor form is exercised.
LongitudinalStabilityDerivatives StabilitySet() {
  LongitudinalStabilityDerivatives d;
  d.Xu = -0.02, d.Xa = 4.0, d.Zu = -0.2, d.Za = -150.0, d.Zadot = -2.0,
  d.Zq = -5.0;
  d.Mu = 0.0005, d.Ma = -6.0, d.Madot = -0.4, d.Mq = -1.5;
  d.controls = {{"de", 0.3, -10.0, -8.0}};
  return d;
}

FlightCondition Condition(double alpha0 = 0.0) {
  FlightCondition fc;
  fc.airspeed = 120.0, fc.alpha0 = alpha0, fc.gamma0 = 0.05;
  return fc;
}

TEST(LongitudinalStability, DescriptorMatrices) {
  const FlightCondition fc = Condition();
  const auto d = StabilitySet();
  const DescriptorModel m = LongitudinalStabilityDescriptor(fc, d);
  const double V = fc.airspeed, g = fc.gravity;
  Eigen::Matrix4d E, A;
  E << V, 0, 0, 0, 0, V - d.Zadot, 0, 0, 0, -d.Madot, 1, 0, 0, 0, 0, 1;
  A << V * d.Xu, d.Xa, 0, -g * std::cos(0.05), V * d.Zu, d.Za, V + d.Zq,
      -g * std::sin(0.05), V * d.Mu, d.Ma, d.Mq, 0, 0, 0, 1, 0;
  EXPECT_TRUE((m.E - E).norm() == 0.0);
  EXPECT_TRUE((m.A - A).norm() == 0.0);
  const StateSpaceModel ss = m.Reduce();
  EXPECT_TRUE((E * ss.A - A).norm() < 1e-12);
  std::string why;
  EXPECT_TRUE(LongitudinalStabilityModel(fc, d).IsConsistent(&why)) << why;
}

// With Zadot = Zq = 0 the alpha row of A is the textbook [Zu, Za/V, 1, -g
// sin(th0)/V].
TEST(LongitudinalStability, AlphaRowWithoutRateTerms) {
  auto d = StabilitySet();
  d.Zadot = 0, d.Zq = 0;
  const FlightCondition fc = Condition();
  const StateSpaceModel m = LongitudinalStabilityModel(fc, d);
  EXPECT_NEAR(m.A(1, 0), d.Zu, 1e-15);
  EXPECT_NEAR(m.A(1, 1), d.Za / fc.airspeed, 1e-15);
  EXPECT_NEAR(m.A(1, 2), 1.0, 1e-15);
}

// The body-axis model at alpha0 = 0 with Xw = Xa/V, Zw = Za/V, Mw = Ma/V, Mwdot
// = Madot/V, Zwdot = Zadot/V is the same physics: transformed to [u/V, alpha,
// q, theta] it must give the stability-axis matrices, and the accelerometer
// rows must agree.
TEST(LongitudinalBody, AgreesWithStabilityAxesAtZeroAlpha) {
  const FlightCondition fc = Condition(0.0);
  const auto s = StabilitySet();
  const double V = fc.airspeed;
  LongitudinalBodyDerivatives b;
  b.Xu = s.Xu, b.Xw = s.Xa / V, b.Zu = s.Zu, b.Zw = s.Za / V,
  b.Zwdot = s.Zadot / V, b.Zq = s.Zq;
  b.Mu = s.Mu, b.Mw = s.Ma / V, b.Mwdot = s.Madot / V, b.Mq = s.Mq,
  b.controls = s.controls;
  FlightCondition body_fc = fc;  // body theta0 = alpha0 + gamma0 = gamma0 here
  const StateSpaceModel from_body =
      LongitudinalBodyToStability(LongitudinalBodyModel(body_fc, b), fc);
  const StateSpaceModel stab = LongitudinalStabilityModel(fc, s);
  EXPECT_TRUE((from_body.A - stab.A).norm() < 1e-10 * stab.A.norm())
      << from_body.A << "\n\n"
      << stab.A;
  EXPECT_TRUE((from_body.B - stab.B).norm() < 1e-10 * stab.B.norm());
  const int az_b = FindSignal(from_body.outputs, "az"),
            az_s = FindSignal(stab.outputs, "az");
  ASSERT_GE(az_b, 0);
  ASSERT_GE(az_s, 0);
  EXPECT_TRUE((from_body.C.row(az_b) - stab.C.row(az_s)).norm() <
              1e-9 * stab.C.row(az_s).norm());
  EXPECT_TRUE((from_body.D.row(az_b) - stab.D.row(az_s)).norm() < 1e-9);
}

TEST(LongitudinalBody, AxisTransformRoundTrip) {
  const FlightCondition fc = Condition(0.2);
  LongitudinalBodyDerivatives b;
  b.Xu = -0.04, b.Xw = 0.08, b.Zu = -0.25, b.Zw = -0.9, b.Mu = 0.001,
  b.Mw = -0.03, b.Mwdot = -0.005;
  b.Mq = -0.7, b.controls = {{"de", 0.5, -4.0, -4.2}};
  const StateSpaceModel body = LongitudinalBodyModel(fc, b);
  const StateSpaceModel back =
      LongitudinalStabilityToBody(LongitudinalBodyToStability(body, fc), fc);
  EXPECT_TRUE((back.A - body.A).norm() < 1e-12 * body.A.norm());
  EXPECT_TRUE((back.C - body.C).norm() < 1e-12 * body.C.norm());
}

// Unprimed stability-axis lateral model vs primed body-axis model at alpha0 =
// gamma0 = 0: the descriptor form eliminates Ixz exactly as the primed
// derivatives do, so the state matrices agree after reordering [beta, p, phi,
// r] <-> [beta, p, r, phi].
TEST(Lateral, DescriptorFormEqualsPrimedForm) {
  LateralStabilityDerivatives d;
  d.Yb = -15.0, d.Yp = 0.5, d.Yr = 1.2, d.Lb = -4.0, d.Lp = -1.8, d.Lr = 0.6,
  d.Nb = 1.1;
  d.Np = -0.1, d.Nr = -0.3, d.Ix = 5.55e6, d.Iz = 14.51e6, d.Ixz = 0.8e6;
  d.controls = {{"da", 0.0, 2.0, 0.1}, {"dr", 3.0, 0.3, -1.0}};
  FlightCondition fc;
  fc.airspeed = 90.0;
  const StateSpaceModel stab = LateralStabilityModel(fc, d);
  const StateSpaceModel primed =
      LateralBodyPrimedModel(fc, PrimedFromStability(d, fc.airspeed));
  const StateSpaceModel moved = LateralBodyToStability(primed, fc);
  EXPECT_TRUE((moved.A - stab.A).norm() < 1e-12 * stab.A.norm())
      << moved.A << "\n\n"
      << stab.A;
  EXPECT_TRUE((moved.B - stab.B).norm() < 1e-12 * stab.B.norm());
  const int ay_s = FindSignal(stab.outputs, "ay"),
            ay_p = FindSignal(moved.outputs, "ay");
  EXPECT_TRUE((moved.C.row(ay_p) - stab.C.row(ay_s)).norm() <
              1e-9 * stab.C.row(ay_s).norm());
}

// Airbus A300 inertias (issue #2): Ix = 5.55e6, Iy = 9.72e6, Iz = 14.51e6, Ixz
// = 3.3e4 kg m^2.
TEST(PrimedDerivatives, A300RoundTripAndDescriptorElimination) {
  const double Ix = 5.55e6, Iz = 14.51e6, Ixz = 3.3e4;
  const MomentPair unprimed{-1.234, 0.567};
  const MomentPair primed = PrimedFromUnprimed(unprimed, Ix, Iz, Ixz);
  const MomentPair back = UnprimedFromPrimed(primed, Ix, Iz, Ixz);
  EXPECT_NEAR(back.L, unprimed.L, 1e-15);
  EXPECT_NEAR(back.N, unprimed.N, 1e-15);
  // Independent check: [L'; N'] = [[1, -Ixz/Ix], [-Ixz/Iz, 1]]^-1 [L; N].
  Eigen::Matrix2d E;
  E << 1, -Ixz / Ix, -Ixz / Iz, 1;
  const Eigen::Vector2d p =
      E.inverse() * Eigen::Vector2d(unprimed.L, unprimed.N);
  EXPECT_NEAR(primed.L, p[0], 1e-15);
  EXPECT_NEAR(primed.N, p[1], 1e-15);
}

TEST(PrimedDerivatives, A300WholeSetRoundTrip) {
  LateralStabilityDerivatives d;
  d.Yb = -20.0, d.Yp = 0.3, d.Yr = 1.5, d.Lb = -1.2, d.Lp = -1.1, d.Lr = 0.35,
  d.Nb = 0.6;
  d.Np = -0.07, d.Nr = -0.25, d.Ix = 5.55e6, d.Iz = 14.51e6, d.Ixz = 3.3e4;
  d.controls = {{"da", 0.0, 0.4, 0.02}, {"dr", 2.5, 0.05, -0.4}};
  const double V = 130.0;
  const LateralStabilityDerivatives back =
      StabilityFromPrimed(PrimedFromStability(d, V), V, d.Ix, d.Iz, d.Ixz);
  for (auto [a, b] : {std::pair{back.Yb, d.Yb},
                      {back.Yp, d.Yp},
                      {back.Yr, d.Yr},
                      {back.Lb, d.Lb},
                      {back.Lp, d.Lp},
                      {back.Lr, d.Lr},
                      {back.Nb, d.Nb},
                      {back.Np, d.Np},
                      {back.Nr, d.Nr},
                      {back.controls[1].L, d.controls[1].L},
                      {back.controls[1].N, d.controls[1].N},
                      {back.controls[1].Y, d.controls[1].Y}}) {
    EXPECT_NEAR(a, b, 1e-14 * std::abs(b) + 1e-16);
  }
}

TEST(LinearModels, NonPositiveAirspeedIsAnInputError) {
  FlightCondition fc;
  EXPECT_ANY_THROW(LongitudinalStabilityModel(fc, StabilitySet()));
}

}  // namespace
}  // namespace flightid

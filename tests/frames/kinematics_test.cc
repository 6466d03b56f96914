#include "flightid/frames/kinematics.h"

#include <gtest/gtest.h>

#include <random>

#include "test_util.h"

namespace flightid {
namespace {

TEST(Kinematics, EulerRatesRoundTrip) {
  std::mt19937 rng(testing::Seed());
  std::uniform_real_distribution<double> angle(-1.4, 1.4), rate(-2.0, 2.0);
  for (int i = 0; i < 100; ++i) {
    const Eigen::Vector3d euler(angle(rng), angle(rng), angle(rng));
    const Eigen::Vector3d rates(rate(rng), rate(rng), rate(rng));
    const Eigen::Vector3d body = BodyRatesFromEulerRates(euler, rates);
    EXPECT_TRUE((EulerRatesFromBodyRates(euler, body) - rates).norm() < 1e-10);
  }
}

TEST(Kinematics, BodyRatesFromTheIssueFormulas) {
  // p = phi' - psi' sin(theta); q = theta' cos(phi) + psi' cos(theta) sin(phi);
  // r = -theta' sin(phi) + psi' cos(theta) cos(phi), evaluated by hand at one
  // point.
  const double f = 0.3, t = 0.2, dphi = 0.1, dtheta = -0.05, dpsi = 0.2;
  const Eigen::Vector3d b = BodyRatesFromEulerRates(
      Eigen::Vector3d(f, t, 0.0), Eigen::Vector3d(dphi, dtheta, dpsi));
  EXPECT_NEAR(b[0], dphi - dpsi * std::sin(t), 1e-15);
  EXPECT_NEAR(b[1], dtheta * std::cos(f) + dpsi * std::cos(t) * std::sin(f),
              1e-15);
  EXPECT_NEAR(b[2], -dtheta * std::sin(f) + dpsi * std::cos(t) * std::cos(f),
              1e-15);
}

TEST(Kinematics, GimbalLockIsAClearError) {
  const Eigen::Vector3d euler(0.1, 3.14159265358979323846 / 2.0, 0.0);
  try {
    EulerRatesFromBodyRates(euler, Eigen::Vector3d(0.1, 0.1, 0.1));
    FAIL() << "expected a NumericalError";
  } catch (const NumericalError& e) {
    EXPECT_NE(std::string(e.what()).find("gimbal lock"), std::string::npos);
  }
}

// The quaternion derivative agrees with the Euler-rate path it represents.
TEST(Kinematics, QuaternionDerivativeMatchesEulerRates) {
  const Eigen::Vector3d e0(0.4, -0.3, 1.1), de(0.2, -0.1, 0.3);
  const Eigen::Vector3d omega = BodyRatesFromEulerRates(e0, de);
  const double h = 1e-6;
  const Eigen::Vector3d ep = e0 + h * de, em = e0 - h * de;
  const Eigen::Quaterniond qp = QuaternionFromEuler(ep[0], ep[1], ep[2]);
  const Eigen::Quaterniond qm = QuaternionFromEuler(em[0], em[1], em[2]);
  const Eigen::Vector4d numeric =
      (Eigen::Vector4d(qp.w(), qp.x(), qp.y(), qp.z()) -
       Eigen::Vector4d(qm.w(), qm.x(), qm.y(), qm.z())) /
      (2 * h);
  const Eigen::Vector4d analytic =
      QuaternionDerivative(QuaternionFromEuler(e0[0], e0[1], e0[2]), omega);
  EXPECT_TRUE((numeric - analytic).norm() < 1e-8)
      << numeric.transpose() << " vs " << analytic.transpose();
}

TEST(Kinematics, AirDataRoundTripAndSmallAngles) {
  const Eigen::Vector3d v = VelocityFromAirData(70.0, 0.1, -0.05);
  const AirData<double> a = AirDataFromVelocity(v);
  EXPECT_NEAR(a.airspeed, 70.0, 1e-12);
  EXPECT_NEAR(a.alpha, 0.1, 1e-14);
  EXPECT_NEAR(a.beta, -0.05, 1e-14);
  // Small angles: alpha ~ w/u, beta ~ v/V.
  const AirData<double> s =
      AirDataFromVelocity(Eigen::Vector3d(100.0, 0.01, 0.02));
  EXPECT_NEAR(s.alpha, 0.02 / 100.0, 1e-9);
  EXPECT_NEAR(s.beta, 0.01 / 100.0, 1e-9);
  EXPECT_THROW(AirDataFromVelocity(Eigen::Vector3d::Zero().eval()),
               NumericalError);
}

TEST(Kinematics, WindTriangle) {
  const Eigen::Vector3d air(60.0, 0.0, 0.0), wind(-10.0, 5.0, 0.0);
  EXPECT_TRUE(
      (GroundVelocity(air, wind) - Eigen::Vector3d(50.0, 5.0, 0.0)).norm() ==
      0.0);
  EXPECT_TRUE((AirVelocity(GroundVelocity(air, wind), wind) - air).norm() ==
              0.0);
}

}  // namespace
}  // namespace flightid

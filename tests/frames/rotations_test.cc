#include "flightid/frames/rotations.h"

#include <gtest/gtest.h>

#include <random>

#include "test_util.h"

namespace flightid {
namespace {

constexpr double kPi = 3.14159265358979323846;

class RandomAttitudes : public ::testing::Test {
 protected:
  std::mt19937 rng{testing::Seed()};
  std::uniform_real_distribution<double> roll{-kPi, kPi}, pitch{-1.5, 1.5},
      yaw{-kPi, kPi};
};

TEST_F(RandomAttitudes, BodyFromNedIsAProperRotation) {
  for (int i = 0; i < 100; ++i) {
    const Matrix3<double> r = BodyFromNed(roll(rng), pitch(rng), yaw(rng));
    EXPECT_TRUE((r * r.transpose() - Matrix3<double>::Identity()).norm() <
                1e-14);
    EXPECT_NEAR(r.determinant(), 1.0, 1e-14);
  }
}

TEST_F(RandomAttitudes, EulerIsTheProductOfThreeElementaryRotations) {
  for (int i = 0; i < 20; ++i) {
    const double f = roll(rng), t = pitch(rng), p = yaw(rng);
    // Passive (coordinate) rotations: R1(phi) R2(theta) R3(psi).
    const Matrix3<double> r1 =
        Eigen::AngleAxisd(-f, Eigen::Vector3d::UnitX()).toRotationMatrix();
    const Matrix3<double> r2 =
        Eigen::AngleAxisd(-t, Eigen::Vector3d::UnitY()).toRotationMatrix();
    const Matrix3<double> r3 =
        Eigen::AngleAxisd(-p, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    EXPECT_TRUE((BodyFromNed(f, t, p) - r1 * r2 * r3).norm() < 1e-14);
    EXPECT_TRUE(
        (NedFromBody(f, t, p) - BodyFromNed(f, t, p).transpose()).norm() ==
        0.0);
  }
}

TEST_F(RandomAttitudes, QuaternionRoundTrip) {
  for (int i = 0; i < 100; ++i) {
    const double f = roll(rng), t = pitch(rng), p = yaw(rng);
    const Eigen::Quaterniond q = QuaternionFromEuler(f, t, p);
    EXPECT_NEAR(q.norm(), 1.0, 1e-14);
    EXPECT_TRUE((q.toRotationMatrix() - NedFromBody(f, t, p)).norm() < 1e-14);
    const Eigen::Vector3d e = EulerFromQuaternion(q);
    EXPECT_NEAR(e[0], f, 1e-10);
    EXPECT_NEAR(e[1], t, 1e-10);
    EXPECT_NEAR(e[2], p, 1e-10);
  }
}

TEST(Rotations, WindAxesPutTheRelativeWindOnX) {
  const double alpha = 0.15, beta = -0.07, V = 80.0;
  const Eigen::Vector3d v_body(V * std::cos(beta) * std::cos(alpha),
                               V * std::sin(beta),
                               V * std::cos(beta) * std::sin(alpha));
  const Eigen::Vector3d v_wind = WindFromBody(alpha, beta) * v_body;
  EXPECT_NEAR(v_wind[0], V, 1e-12);
  EXPECT_NEAR(v_wind[1], 0.0, 1e-12);
  EXPECT_NEAR(v_wind[2], 0.0, 1e-12);
  // Stability axes: no vertical component in the plane of symmetry.
  EXPECT_NEAR((StabilityFromBody(alpha) * v_body)[2], 0.0, 1e-12);
}

TEST(Rotations, SmallAngleLimit) {
  // For small angles body_from_ned = I - [e]x with e = (phi, theta, psi); the
  // neglected terms are second order, so shrinking the angles tenfold shrinks
  // the error a hundredfold.
  auto error = [](double scale) {
    const double f = 1e-3 * scale, t = -2e-3 * scale, p = 3e-3 * scale;
    Matrix3<double> approx;
    approx << 1, p, -t, -p, 1, f, t, -f, 1;
    return (BodyFromNed(f, t, p) - approx).norm();
  };
  EXPECT_NEAR(error(1.0) / error(0.1), 100.0, 1.0);
  EXPECT_LT(error(1.0),
            14e-6);  // |e|^2 = 1.4e-5: the size of a second-order term
}

}  // namespace
}  // namespace flightid

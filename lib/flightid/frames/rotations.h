// Axes systems and their rotations (Etkin & Reid, "Dynamics of Flight", ch. 4;
// Stevens, Lewis & Johnson, "Aircraft Control and Simulation", 3rd ed.,
// sec. 1.3 and 2.4).
//
//   NED (Earth, flat):  x north, y east, z down.
//   Body:               x forward along the fuselage reference line, y right
//   wing, z down. Stability:          body rotated by -alpha about y (x along
//   the projection of the relative
//                       wind in the plane of symmetry).
//   Wind:               stability rotated by beta about z (x along the relative
//   wind).
//
// Rotation matrices are named `b_from_a` and map coordinates: v_b = b_from_a *
// v_a. Euler angles are the 3-2-1 (yaw psi, pitch theta, roll phi) sequence.
// Every function is templated on the scalar so the same code runs with double
// and with ceres::Jet.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>

namespace flightid {

template <typename T>
using Vector3 = Eigen::Matrix<T, 3, 1>;
template <typename T>
using Matrix3 = Eigen::Matrix<T, 3, 3>;

// body_from_ned = R1(phi) R2(theta) R3(psi).
template <typename T>
Matrix3<T> BodyFromNed(const T& phi, const T& theta, const T& psi) {
  using std::cos;
  using std::sin;
  const T cf = cos(phi), sf = sin(phi), ct = cos(theta), st = sin(theta),
          cp = cos(psi), sp = sin(psi);
  Matrix3<T> r;
  // clang-format off
  r << ct * cp, ct * sp, -st,
       sf * st * cp - cf * sp, sf * st * sp + cf * cp, sf * ct,
       cf * st * cp + sf * sp, cf * st * sp - sf * cp, cf * ct;
  // clang-format on
  return r;
}

template <typename T>
Matrix3<T> NedFromBody(const T& phi, const T& theta, const T& psi) {
  return BodyFromNed(phi, theta, psi).transpose();
}

// stability_from_body: rotation by alpha about the body y axis, x_s = cos(a)
// x_b + sin(a) z_b.
template <typename T>
Matrix3<T> StabilityFromBody(const T& alpha) {
  using std::cos;
  using std::sin;
  Matrix3<T> r;
  // clang-format off
  r << cos(alpha), T(0), sin(alpha),
       T(0), T(1), T(0),
       -sin(alpha), T(0), cos(alpha);
  // clang-format on
  return r;
}

// wind_from_stability: rotation by beta about the stability z axis.
template <typename T>
Matrix3<T> WindFromStability(const T& beta) {
  using std::cos;
  using std::sin;
  Matrix3<T> r;
  // clang-format off
  r << cos(beta), sin(beta), T(0),
       -sin(beta), cos(beta), T(0),
       T(0), T(0), T(1);
  // clang-format on
  return r;
}

template <typename T>
Matrix3<T> WindFromBody(const T& alpha, const T& beta) {
  return WindFromStability(beta) * StabilityFromBody(alpha);
}

// Unit quaternion (w, x, y, z) of the 3-2-1 rotation: ned_from_body as a
// rotation operator.
template <typename T>
Eigen::Quaternion<T> QuaternionFromEuler(const T& phi,
                                         const T& theta,
                                         const T& psi) {
  using std::cos;
  using std::sin;
  const T cf = cos(phi / T(2)), sf = sin(phi / T(2)), ct = cos(theta / T(2)),
          st = sin(theta / T(2)), cp = cos(psi / T(2)), sp = sin(psi / T(2));
  return Eigen::Quaternion<T>(
      cf * ct * cp + sf * st * sp, sf * ct * cp - cf * st * sp,
      cf * st * cp + sf * ct * sp, cf * ct * sp - sf * st * cp);
}

// Euler angles (phi, theta, psi) of a unit quaternion; theta in [-pi/2, pi/2].
template <typename T>
Vector3<T> EulerFromQuaternion(const Eigen::Quaternion<T>& q) {
  using std::asin;
  using std::atan2;
  const T w = q.w(), x = q.x(), y = q.y(), z = q.z();
  T s = T(2) * (w * y - x * z);
  if (s > T(1)) s = T(1);
  if (s < T(-1)) s = T(-1);
  return Vector3<T>(
      atan2(T(2) * (w * x + y * z), T(1) - T(2) * (x * x + y * y)), asin(s),
      atan2(T(2) * (w * z + x * y), T(1) - T(2) * (y * y + z * z)));
}

// Quaternion kinematics q' = 1/2 q (x) [0, omega_in_body] (Stevens & Lewis
// eq. 1.8-15).
template <typename T>
Eigen::Matrix<T, 4, 1> QuaternionDerivative(const Eigen::Quaternion<T>& q,
                                            const Vector3<T>& omega_in_body) {
  const T p = omega_in_body[0], qq = omega_in_body[1], r = omega_in_body[2];
  Eigen::Matrix<T, 4, 1> d;
  // clang-format off
  d << T(-0.5) * (q.x() * p + q.y() * qq + q.z() * r),
       T(0.5) * (q.w() * p + q.y() * r - q.z() * qq),
       T(0.5) * (q.w() * qq + q.z() * p - q.x() * r),
       T(0.5) * (q.w() * r + q.x() * qq - q.y() * p);
  // clang-format on
  return d;
}

}  // namespace flightid

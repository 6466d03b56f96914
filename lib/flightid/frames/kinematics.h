// Rotational kinematics and air data (Stevens, Lewis & Johnson, sec. 1.3
// and 2.3).
//
//   Body rates from Euler rates:  p = phi' - psi' sin(theta)
//                                 q = theta' cos(phi) + psi' cos(theta)
//                                 sin(phi) r = -theta' sin(phi) + psi'
//                                 cos(theta) cos(phi)
//   and the inverse, singular at theta = +-90 deg (gimbal lock: use quaternions
//   there). Air data: V = |v|, alpha = atan(w/u), beta = asin(v/V); u = V
//   cos(b) cos(a), v = V sin(b), w = V cos(b) sin(a). Wind triangle: v_ground =
//   v_air + v_wind (all in NED).
#pragma once

#include <cmath>
#include <string>

#include "flightid/core/error.h"
#include "flightid/frames/rotations.h"

namespace flightid {

// Closest approach to theta = +-90 deg at which the Euler-rate transform is
// still evaluated.
inline constexpr double kGimbalLockCosine = 1e-6;

template <typename T>
Vector3<T> BodyRatesFromEulerRates(const Vector3<T>& euler,
                                   const Vector3<T>& euler_rates) {
  using std::cos;
  using std::sin;
  const T phi = euler[0], theta = euler[1];
  const T dphi = euler_rates[0], dtheta = euler_rates[1], dpsi = euler_rates[2];
  return Vector3<T>(dphi - dpsi * sin(theta),
                    dtheta * cos(phi) + dpsi * cos(theta) * sin(phi),
                    -dtheta * sin(phi) + dpsi * cos(theta) * cos(phi));
}

// phi' = p + tan(theta)(q sin(phi) + r cos(phi)), theta' = q cos(phi) - r
// sin(phi), psi' = (q sin(phi) + r cos(phi)) / cos(theta). Throws
// NumericalError near theta = +-90 deg.
template <typename T>
Vector3<T> EulerRatesFromBodyRates(const Vector3<T>& euler,
                                   const Vector3<T>& body_rates) {
  using std::abs;
  using std::cos;
  using std::sin;
  const T phi = euler[0], theta = euler[1];
  const T ct = cos(theta);
  if (abs(ct) < T(kGimbalLockCosine)) {
    throw NumericalError(
        "Euler-rate transform is singular at theta = +-90 deg (gimbal lock); "
        "use quaternion "
        "attitude for this motion");
  }
  const T p = body_rates[0], q = body_rates[1], r = body_rates[2];
  const T qs_rc = q * sin(phi) + r * cos(phi);
  return Vector3<T>(p + sin(theta) / ct * qs_rc, q * cos(phi) - r * sin(phi),
                    qs_rc / ct);
}

template <typename T>
struct AirData {
  T airspeed;  // m/s
  T alpha;     // rad
  T beta;      // rad
};

template <typename T>
AirData<T> AirDataFromVelocity(const Vector3<T>& velocity_in_body) {
  using std::asin;
  using std::atan2;
  using std::sqrt;
  const T V = velocity_in_body.norm();
  if (!(V > T(0)))
    throw NumericalError("air-data angles are undefined at zero airspeed");
  return {V, atan2(velocity_in_body[2], velocity_in_body[0]),
          asin(velocity_in_body[1] / V)};
}

template <typename T>
Vector3<T> VelocityFromAirData(const T& airspeed,
                               const T& alpha,
                               const T& beta) {
  using std::cos;
  using std::sin;
  return Vector3<T>(airspeed * cos(beta) * cos(alpha), airspeed * sin(beta),
                    airspeed * cos(beta) * sin(alpha));
}

// Wind triangle in NED: ground velocity = air-relative velocity + wind
// velocity.
template <typename T>
Vector3<T> GroundVelocity(const Vector3<T>& air_velocity_in_ned,
                          const Vector3<T>& wind_in_ned) {
  return air_velocity_in_ned + wind_in_ned;
}

template <typename T>
Vector3<T> AirVelocity(const Vector3<T>& ground_velocity_in_ned,
                       const Vector3<T>& wind_in_ned) {
  return ground_velocity_in_ned - wind_in_ned;
}

}  // namespace flightid

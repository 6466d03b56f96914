// Linear small-perturbation models from dimensional stability derivatives
// (Etkin & Reid ch. 6-7; Nelson, "Flight Stability and Automatic Control", ch.
// 4-5; Heffley & Jewell, NASA CR-2144). Dimensional derivatives are forces per
// unit mass and moments per unit inertia, SI units: Xu = (1/m) dX/du [1/s], Za
// = (1/m) dZ/dalpha [m/s^2], Ma = (1/Iy) dM/dalpha [1/s^2], ...
//
// Longitudinal, stability axes, x = [u/V, alpha, q, theta], descriptor form E
// x' = A_E x + B_E u:
//   E   = [[V,0,0,0], [0,V-Zadot,0,0], [0,-Madot,1,0], [0,0,0,1]]
//   A_E = [[V Xu, Xa, 0, -g cos th0], [V Zu, Za, V+Zq, -g sin th0], [V Mu, Ma,
//   Mq, 0], [0,0,1,0]] B_E = [Xd, Zd, Md, 0]^T per control
// Longitudinal, body axes with trim alpha0 (CR-2144), x = [u, w, q, theta]:
//   u' = Xu u + Xw w - W0 q - g cos th0 theta,  (1-Zwdot) w' = Zu u + Zw w +
//   (U0+Zq) q - g sin th0 theta, q' = Mu u + Mw w + Mq q + Mwdot w',  theta' =
//   q;   U0 = V cos a0, W0 = V sin a0, th0 = a0 + g0.
// Lateral, stability axes, x = [beta, p, phi, r], unprimed derivatives with
// Ixz:
//   E   = [[V,0,0,0], [0,1,0,-Ixz/Ix], [0,0,1,0], [0,-Ixz/Iz,0,1]]
//   A_E = [[Yb, Yp, g cos th0, Yr - V], [Lb, Lp, 0, Lr], [0,1,0,0], [Nb, Np, 0,
//   Nr]]
// Lateral, body axes with alpha0, primed derivatives (CR-2144), x = [beta, p,
// r, phi]:
//   beta' = Yv beta + (Yp* + sin a0) p + (Yr* - cos a0) r + (g cos th0 / V) phi
//   p' = L'b beta + L'p p + L'r r,  r' = N'b beta + N'p p + N'r r,  phi' = p +
//   tan th0 r
//
// Outputs (C, D): the states, plus accelerometer specific forces at the c.g.
// (positive along the body axes) and the normal load factor: az = Z/m = w' - U0
// q + g sin th0 theta (body), = V (alpha' - q) + g sin th0 theta (stability);
// nz = -az / g; ay = Y/m.
#pragma once

#include <string>
#include <vector>

#include "flightid/core/state_space.h"

namespace flightid {

struct FlightCondition {
  double airspeed = 0.0;  // V, m/s (true airspeed)
  double alpha0 = 0.0;    // trim angle of attack of the body x axis, rad (0 in
                          // stability axes)
  double gamma0 = 0.0;    // flight-path angle, rad
  double gravity = 9.80665;  // m/s^2
  // Pitch attitude of the reference axes: alpha0 + gamma0 (body), gamma0
  // (stability).
  double BodyTheta0() const { return alpha0 + gamma0; }
};

struct LongitudinalControl {
  std::string name;  // e.g. "de"
  double X = 0.0, Z = 0.0,
         M = 0.0;  // m/s^2, m/s^2, 1/s^2 per rad (or per unit)
};

struct LateralControl {
  std::string name;  // "da", "dr"
  double Y =
      0.0;  // m/s^2 per rad (stability form) or Y/V in 1/s (primed body form)
  double L = 0.0, N = 0.0;  // 1/s^2 per rad
};

struct LongitudinalStabilityDerivatives {
  double Xu = 0, Xa = 0, Zu = 0, Za = 0, Zadot = 0, Zq = 0, Mu = 0, Ma = 0,
         Madot = 0, Mq = 0;
  std::vector<LongitudinalControl> controls;
};

struct LongitudinalBodyDerivatives {
  double Xu = 0, Xw = 0, Zu = 0, Zw = 0, Zwdot = 0, Zq = 0, Mu = 0, Mw = 0,
         Mwdot = 0, Mq = 0;
  std::vector<LongitudinalControl> controls;
};

// Unprimed, stability axes; Y derivatives in m/s^2 (per rad) and m/s (per
// rad/s).
struct LateralStabilityDerivatives {
  double Yb = 0, Yp = 0, Yr = 0, Lb = 0, Lp = 0, Lr = 0, Nb = 0, Np = 0, Nr = 0;
  double Ix = 0, Iz = 0, Ixz = 0;  // kg m^2
  std::vector<LateralControl> controls;
};

// Primed (Ixz eliminated), body axes; Yv = Yb/V [1/s], Yp_star = Yp/V and
// Yr_star = Yr/V [-]; control Y = Y_delta / V [1/s].
struct LateralPrimedDerivatives {
  double Yv = 0, Yp_star = 0, Yr_star = 0;
  double Lb = 0, Lp = 0, Lr = 0, Nb = 0, Np = 0, Nr = 0;
  std::vector<LateralControl> controls;
};

DescriptorModel LongitudinalStabilityDescriptor(
    const FlightCondition& fc, const LongitudinalStabilityDerivatives& d);
StateSpaceModel LongitudinalStabilityModel(
    const FlightCondition& fc, const LongitudinalStabilityDerivatives& d);
DescriptorModel LongitudinalBodyDescriptor(
    const FlightCondition& fc, const LongitudinalBodyDerivatives& d);
StateSpaceModel LongitudinalBodyModel(const FlightCondition& fc,
                                      const LongitudinalBodyDerivatives& d);
DescriptorModel LateralStabilityDescriptor(
    const FlightCondition& fc, const LateralStabilityDerivatives& d);
StateSpaceModel LateralStabilityModel(const FlightCondition& fc,
                                      const LateralStabilityDerivatives& d);
StateSpaceModel LateralBodyPrimedModel(const FlightCondition& fc,
                                       const LateralPrimedDerivatives& d);

// Primed <-> unprimed moment derivatives, G = 1 / (1 - Ixz^2 / (Ix Iz)):
//   L' = G (L + (Ixz/Ix) N),  N' = G (N + (Ixz/Iz) L);   L = L' - (Ixz/Ix) N',
//   N = N' - (Ixz/Iz) L'.
struct MomentPair {
  double L = 0.0, N = 0.0;
};
MomentPair PrimedFromUnprimed(MomentPair unprimed,
                              double Ix,
                              double Iz,
                              double Ixz);
MomentPair UnprimedFromPrimed(MomentPair primed,
                              double Ix,
                              double Iz,
                              double Ixz);

// The whole lateral set (Y derivatives divided by V for the primed form).
LateralPrimedDerivatives PrimedFromStability(
    const LateralStabilityDerivatives& d, double airspeed);
LateralStabilityDerivatives StabilityFromPrimed(
    const LateralPrimedDerivatives& d,
    double airspeed,
    double Ix,
    double Iz,
    double Ixz);

// Exact similarity transforms between the axis systems of the same model
// (eigenvalues are unchanged): body [u, w, q, theta] -> stability [u/V, alpha,
// q, theta] with u_s = cos(a0) u + sin(a0) w, w_s = -sin(a0) u + cos(a0) w,
// alpha = w_s / V; and body [beta, p, r, phi] -> stability [beta, p, phi, r]
// with p_s = cos(a0) p + sin(a0) r, r_s = -sin(a0) p + cos(a0) r.
StateSpaceModel LongitudinalBodyToStability(const StateSpaceModel& body,
                                            const FlightCondition& fc);
StateSpaceModel LongitudinalStabilityToBody(const StateSpaceModel& stab,
                                            const FlightCondition& fc);
StateSpaceModel LateralBodyToStability(const StateSpaceModel& body,
                                       const FlightCondition& fc);
StateSpaceModel LateralStabilityToBody(const StateSpaceModel& stab,
                                       const FlightCondition& fc);

}  // namespace flightid

// The built-in functions of model files, written as expressions of their
// arguments (core/expression.h, InlineFunction) so that simulation, trim,
// linearization and identification differentiate them exactly like the rest
// of a model:
//
//   density(h)          kg/m^3   U.S. Standard Atmosphere 1976
//   pressure(h)         Pa         (flightid/atmosphere/standard_atmosphere.h),
//   temperature(h)      K          h the geometric altitude in m, 0 to 86 km;
//   speed_of_sound(h)   m/s        held at the end values outside (temperature
//                                  is the molecular-scale T_M, the kinetic
//                                  temperature below 80 km)
//   euler_phi_dot(phi, theta, p, q, r)    rad/s   3-2-1 Euler-angle rates from
//   euler_theta_dot(phi, q, r)            rad/s   the body rates (Stevens,
//   euler_psi_dot(phi, theta, q, r)       rad/s   Lewis & Johnson 2016, eq.
//                                                 1.4-4; flightid/frames/
//                                                 kinematics.h)
//
// The atmosphere per layer i (base H_i, lapse L_i, base temperature T_i and
// pressure P_i), with the geopotential altitude H = r0 h / (r0 + h) and
// Hc_i = min(max(H, H_i), H_i+1):
//   T_M = T_0 + sum_i L_i (Hc_i - H_i)
//   P   = P_0 prod_i f_i,  f_i = ((T_i + L_i (Hc_i - H_i)) / T_i)^(-g0 M0 /
//         (R* L_i)), or exp(-g0 M0 (Hc_i - H_i) / (R* T_i)) where L_i = 0
//   rho = P M0 / (R* T_M),  a = sqrt(gamma R* T_M / M0)
// which is the standard's piecewise law written once for every altitude:
// each factor is 1 below its layer and constant above it.
#pragma once

#include <vector>

#include "flightid/core/expression.h"

namespace flightid {

const std::vector<InlineFunction>& BuiltinFunctions();

}  // namespace flightid

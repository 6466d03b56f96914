// Nondimensional stability coefficients <-> dimensional derivatives (Nelson,
// "Flight Stability and Automatic Control", 2nd ed., Tables 3.5 and 4.x; Etkin
// & Reid, Table 4.4), stability axes. With qbar S = q_S:
//   X_a = q_S CX_a / m,            X_q = q_S cbar CX_q / (2 m V),      X_de =
//   q_S CX_de / m Z_* likewise with CZ;          M_a = q_S cbar Cm_a / Iy, M_q
//   = q_S cbar^2 Cm_q / (2 Iy V) Y_b = q_S CY_b / m,            Y_p = q_S b
//   CY_p / (2 m V) L_b = q_S b Cl_b / Ix,         L_p = q_S b^2 Cl_p / (2 Ix V)
//   (N with Iz, Cn) X_u = q_S (2 CX0 + CX_u) / (m V),  Z_u = q_S (2 CZ0 + CZ_u)
//   / (m V), M_u = q_S cbar (2 Cm0 + Cm_u) / (Iy V),   where C*_u = V dC*/dV.
// Derivatives with respect to alpha-dot, q, p, r use the normalized rates
// alpha-dot cbar/2V, q cbar/2V, p b/2V, r b/2V. Angles in rad.
#pragma once

#include <map>
#include <string>

namespace flightid {

struct ReferenceQuantities {
  double dynamic_pressure = 0;    // Pa
  double wing_area = 0;           // m^2
  double chord = 0;               // m (mean aerodynamic chord)
  double span = 0;                // m
  double mass = 0;                // kg
  double Ix = 0, Iy = 0, Iz = 0;  // kg m^2
  double airspeed = 0;            // m/s
  bool Check(std::string* why) const;
};

using NamedValues = std::map<std::string, double>;

// Converts every coefficient it knows (CXa, CZq, Cmq, CYb, Clp, Cnr, CXde, ...;
// CX0, CZ0 and Cm0 are used by the u-derivatives) into dimensional derivatives
// (Xa, Zq, Mq, Yb, Lp, Nr, Xde,
// ...). Unknown names are ignored by design: callers pass a whole coefficient
// table.
NamedValues DimensionalFromCoefficients(const NamedValues& coefficients,
                                        const ReferenceQuantities& ref);
// The inverse; `trim_coefficients` supplies CX0, CZ0, Cm0 for the
// u-derivatives.
NamedValues CoefficientsFromDimensional(const NamedValues& dimensional,
                                        const ReferenceQuantities& ref,
                                        const NamedValues& trim_coefficients);

// Stability-axis force coefficients from lift and drag (at alpha = 0 of the
// stability axes): CX = -CD, CZ = -CL, plus CX_a = CL0 - CD_a and CZ_a = -CL_a
// - CD0.
NamedValues StabilityAxisFromLiftDrag(const NamedValues& lift_drag);

}  // namespace flightid

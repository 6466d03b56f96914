# The body-axis half of the nonlinear 6-DOF models (six_dof.yaml with Euler angles,
# six_dof_quaternion.yaml with a quaternion): flat, non-rotating Earth, body axes with the product
# of inertia Ixz (Stevens, Lewis & Johnson 2016, eqs. 1.7-18 to 1.7-26; Etkin & Reid 1996,
# ch. 4). Not a model by itself: the including file gives the attitude, as the body components
# of gravity gx gy gz, and its kinematics. States: body velocities u v w, body rates p q r.
# Inputs: elevator, aileron, rudder; the thrust, as a measured force FE and/or from the throttle
# dT by T = kT rho (V/VT)^lamT dT (lamT = 0 for a jet, about -1 for a propeller; VT = 1 m/s
# makes the power dimensionless, so kT is in N m^3/kg whatever lamT is), along a line inclined
# by sigmaT to the body x axis and zT below the c.g. (pitching moment zT T cos(sigmaT)). The
# aerodynamics see the air-relative velocity (u - ug, v - vg, w - wg) and rates (p - pg, q - qg,
# r - rg), with the gust velocities ug vg wg and rates pg qg rg in body axes; the including files
# declare them: as inputs (six_dof_gust_inputs.yaml: zero in still air, Dryden turbulence from
# `turbulence:` in a maneuver file) or from the states of the Dryden forming filters
# (six_dof_dryden.yaml, which filter error fits).
#   forces  X = qbar S (-CD cos(alpha) + CL sin(alpha)),  Y = qbar S CY,
#           Z = qbar S (-CD sin(alpha) - CL cos(alpha))   (CD, CL in stability axes, CY body)
#   moments L = qbar S b Cl,  M = qbar S cbar Cm,  N = qbar S b Cn
# with rates made nondimensional by b/2V and cbar/2V. The mass, geometry and longitudinal
# coefficients are those of longitudinal_point_mass.yaml (a representative 7.5-t business jet
# at 4 km, not a published data set); the lateral-directional derivatives are handbook-typical
# values for that class. The parameters trim the aircraft in wings-level flight at V = 104.67
# m/s, alpha = theta = 0.05 rad, de = -0.02 rad, FE = 8000 N (tests/models/six_dof_test.cc).
states:
  u: m/s
  v: m/s
  w: m/s
  p: rad/s
  q: rad/s
  r: rad/s
inputs:
  de: rad
  da: rad
  dr: rad
  FE: N
  dT: "-"
parameters:
  CD0:  {value: 0.0431717, unit: "-"}
  CDa:  {value: 0.3, unit: 1/rad}
  CL0:  {value: 0.310647, unit: "-"}
  CLa:  {value: 4.5, unit: 1/rad}
  CLq:  {value: 6.0, unit: "-"}
  CLde: {value: 0.3, unit: 1/rad}
  Cm0:  {value: 0.019, unit: "-"}
  Cma:  {value: -0.9, unit: 1/rad}
  Cmq:  {value: -15.0, unit: "-"}
  Cmde: {value: -1.3, unit: 1/rad}
  CYb:  {value: -0.6, unit: 1/rad}
  CYdr: {value: 0.15, unit: 1/rad}
  Clb:  {value: -0.08, unit: 1/rad}
  Clp:  {value: -0.45, unit: "-"}
  Clr:  {value: 0.1, unit: "-"}
  Clda: {value: -0.1, unit: 1/rad}
  Cldr: {value: 0.01, unit: 1/rad}
  Cnb:  {value: 0.1, unit: 1/rad}
  Cnp:  {value: -0.03, unit: "-"}
  Cnr:  {value: -0.15, unit: "-"}
  Cnda: {value: 0.005, unit: 1/rad}
  Cndr: {value: -0.07, unit: 1/rad}
  kT:   {value: 24400, unit: N*m^3/kg, free: false}
  lamT: {value: 0, unit: "-", free: false}
constants:
  m:      {value: 7472, unit: kg}
  Ix:     {value: 30000, unit: kg*m^2}
  Iy:     {value: 49000, unit: kg*m^2}
  Iz:     {value: 75000, unit: kg*m^2}
  Ixz:    {value: 2000, unit: kg*m^2}
  S:      {value: 30.48, unit: m^2}
  cbar:   {value: 2.29, unit: m}
  b:      {value: 14.5, unit: m}
  rho:    {value: 0.81935, unit: kg/m^3}
  g:      {value: 9.80665, unit: m/s^2}
  sigmaT: {value: 3.0, unit: deg}
  zT:     {value: 0.0, unit: m}
  VT:     {value: 1.0, unit: m/s}
definitions:
  - ua = u - ug
  - va = v - vg
  - wa = w - wg
  - V = sqrt(ua^2 + va^2 + wa^2)
  - alpha = atan2(wa, ua)
  - beta = asin(va/V)
  - qbar = 0.5*rho*V^2
  - phat = (p - pg)*b/(2*V)
  - qhat = (q - qg)*cbar/(2*V)
  - rhat = (r - rg)*b/(2*V)
  - CD = CD0 + CDa*alpha
  - CL = CL0 + CLa*alpha + CLq*qhat + CLde*de
  - Cm = Cm0 + Cma*alpha + Cmq*qhat + Cmde*de
  - CY = CYb*beta + CYdr*dr
  - Cl = Clb*beta + Clp*phat + Clr*rhat + Clda*da + Cldr*dr
  - Cn = Cnb*beta + Cnp*phat + Cnr*rhat + Cnda*da + Cndr*dr
  - T = FE + kT*rho*(V/VT)^lamT*dT
  - X = qbar*S*(-CD*cos(alpha) + CL*sin(alpha)) + T*cos(sigmaT)
  - Y = qbar*S*CY
  - Z = qbar*S*(-CD*sin(alpha) - CL*cos(alpha)) - T*sin(sigmaT)
  - Lm = qbar*S*b*Cl
  - Mm = qbar*S*cbar*Cm + zT*T*cos(sigmaT)
  - Nm = qbar*S*b*Cn
  - Gamma = Ix*Iz - Ixz^2
equations:
  - u_dot = r*v - q*w + gx + X/m
  - v_dot = p*w - r*u + gy + Y/m
  - w_dot = q*u - p*v + gz + Z/m
  - p_dot = (Iz*Lm + Ixz*Nm + Ixz*(Ix - Iy + Iz)*p*q - (Iz*(Iz - Iy) + Ixz^2)*q*r)/Gamma
  - q_dot = (Mm + (Iz - Ix)*p*r - Ixz*(p^2 - r^2))/Iy
  - r_dot = (Ixz*Lm + Ix*Nm + ((Ix - Iy)*Ix + Ixz^2)*p*q - Ixz*(Ix - Iy + Iz)*q*r)/Gamma
outputs:
  V: {unit: m/s, equation: V}
  alpha: {unit: rad, equation: alpha}
  beta: {unit: rad, equation: beta}
  p: rad/s
  q: rad/s
  r: rad/s
  ax: {unit: m/s^2, equation: X/m}
  ay: {unit: m/s^2, equation: Y/m}
  az: {unit: m/s^2, equation: Z/m}

# Nonlinear longitudinal point-mass model in nondimensional coefficients: flat Earth, still air,
# thrust FE (a measured input) inclined by sigmaT to the body x axis. The structure is the
# classic one of output-error textbooks (Jategaonkar 2015, the HFB-320 example of chapters 3-4;
# Klein & Morelli 2006, sec. 3.4):
#   V'     = -qbar S CD/m + FE cos(alpha + sigmaT)/m - g sin(theta - alpha)
#   alpha' = -qbar S CL/(m V) + q + g cos(theta - alpha)/V - FE sin(alpha + sigmaT)/(m V)
#   theta' = q
#   q'     = qbar S cbar Cm / Iy
# with CD, CL, Cm linear in V/V0, alpha, q cbar/(2 V0) and de. The constants are representative of
# a 7.5-t business jet at 4 km (rho from the US Standard Atmosphere 1976 at 4000 m); they are not
# a published data set. The parameter values trim the aircraft in level flight at V0 = 104.67
# m/s, alpha = 0.05 rad, de = -0.02 rad, FE = 8000 N (tests/identify/nonlinear_model_test.cc
# checks it), so they serve as the truth of synthetic studies.
name: longitudinal_point_mass
description: Nonlinear longitudinal point-mass model, coefficients CD CL Cm, thrust as input
states:
  V: m/s
  alpha: rad
  theta: rad
  q: rad/s
inputs:
  de: rad
  FE: N
parameters:
  CD0:  {value: 0.0231717, unit: "-"}
  CDV:  {value: 0.02, unit: "-"}
  CDa:  {value: 0.3, unit: 1/rad}
  CL0:  {value: 0.204647, unit: "-"}
  CLV:  {value: 0.1, unit: "-"}
  CLa:  {value: 4.5, unit: 1/rad}
  Cm0:  {value: 0.009, unit: "-"}
  CmV:  {value: 0.01, unit: "-"}
  Cma:  {value: -0.9, unit: 1/rad}
  Cmq:  {value: -15.0, unit: "-"}
  Cmde: {value: -1.3, unit: 1/rad}
constants:
  m:      {value: 7472, unit: kg}
  Iy:     {value: 49000, unit: kg*m^2}
  S:      {value: 30.48, unit: m^2}
  cbar:   {value: 2.29, unit: m}
  rho:    {value: 0.81935, unit: kg/m^3}
  V0:     {value: 104.67, unit: m/s}
  g:      {value: 9.80665, unit: m/s^2}
  sigmaT: {value: 3.0, unit: deg}
definitions:
  - qbar = 0.5*rho*V^2
  - CD = CD0 + CDV*V/V0 + CDa*alpha
  - CL = CL0 + CLV*V/V0 + CLa*alpha
  - Cm = Cm0 + CmV*V/V0 + Cma*alpha + Cmq*q*cbar/(2*V0) + Cmde*de
  - gamma = theta - alpha
equations:
  - V_dot = -qbar*S*CD/m + FE*cos(alpha + sigmaT)/m - g*sin(gamma)
  - alpha_dot = -qbar*S*CL/(m*V) + q + g*cos(gamma)/V - FE*sin(alpha + sigmaT)/(m*V)
  - theta_dot = q
  - q_dot = qbar*S*cbar*Cm/Iy
outputs:
  V: m/s
  alpha: rad
  theta: rad
  q: rad/s
  qdot: {unit: rad/s^2, equation: q_dot}
  ax: {unit: m/s^2, equation: (qbar*S*(CL*sin(alpha) - CD*cos(alpha)) + FE*cos(sigmaT))/m}
  az: {unit: m/s^2, equation: (-qbar*S*(CL*cos(alpha) + CD*sin(alpha)) - FE*sin(sigmaT))/m}

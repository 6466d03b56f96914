# The Euler-angle half of the nonlinear 6-DOF models six_dof.yaml (gusts as inputs) and
# six_dof_dryden.yaml (gusts from Dryden forming-filter states): the body-axis dynamics and
# aerodynamics of six_dof_body.yaml (states u v w p q r, inputs de da dr FE dT), the 3-2-1 Euler
# angles phi theta psi and the NED position north east h (h = -down) (Stevens, Lewis & Johnson
# 2016, eqs. 1.7-21 and 1.7-25; Etkin & Reid 1996, ch. 4). Not a model by itself: the including
# file declares the gust velocities ug vg wg and rates pg qg rg. The kinematics are singular at
# theta = +-90 deg; six_dof_quaternion.yaml has none. The outputs gamma, turn_rate and nz are
# held by the trims of steady climbs, coordinated turns and pull-ups
# (tests/trim/model_trim_test.cc).
include: six_dof_body.yaml
states:
  phi: rad
  theta: rad
  psi: rad
  north: m
  east: m
  h: m
definitions:
  - gx = -g*sin(theta)
  - gy = g*cos(theta)*sin(phi)
  - gz = g*cos(theta)*cos(phi)
equations:
  # The Euler-angle kinematics are the built-in functions of model files (the same expressions:
  # euler_phi_dot = p + (q sin(phi) + r cos(phi)) tan(theta), ...; flightid/models/
  # builtin_functions.h).
  - phi_dot = euler_phi_dot(phi, theta, p, q, r)
  - theta_dot = euler_theta_dot(phi, q, r)
  - psi_dot = euler_psi_dot(phi, theta, q, r)
  - north_dot = u*cos(theta)*cos(psi) + v*(sin(phi)*sin(theta)*cos(psi) - cos(phi)*sin(psi)) + w*(cos(phi)*sin(theta)*cos(psi) + sin(phi)*sin(psi))
  - east_dot = u*cos(theta)*sin(psi) + v*(sin(phi)*sin(theta)*sin(psi) + cos(phi)*cos(psi)) + w*(cos(phi)*sin(theta)*sin(psi) - sin(phi)*cos(psi))
  - h_dot = u*sin(theta) - v*sin(phi)*cos(theta) - w*cos(phi)*cos(theta)
outputs:
  phi: rad
  theta: rad
  psi: rad
  h: m
  # The flight path, for trims: climb angle, turn rate and normal load factor.
  gamma: {unit: rad, equation: "asin(h_dot/sqrt(north_dot^2 + east_dot^2 + h_dot^2))"}
  turn_rate: {unit: rad/s, equation: psi_dot}
  nz: {unit: "-", equation: -Z/(m*g)}
  # Mach number in the 1976 standard atmosphere at the altitude flown (the dynamics use the
  # constant density rho of six_dof_body.yaml, the standard's value at 4 km).
  mach: {unit: "-", equation: V/speed_of_sound(h)}

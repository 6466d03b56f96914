# Nonlinear six-degree-of-freedom rigid-body model with a quaternion attitude: the body-axis
# dynamics and aerodynamics of six_dof_body.yaml, the unit quaternion (q0, q1, q2, q3) of the
# body-to-NED rotation (scalar first) and the NED position (Stevens, Lewis & Johnson 2016,
# eqs. 1.8-15 and 1.8-18). No singularity at theta = +-90 deg. The kinematics carry the
# normalizing term kq (1 - |q|^2) q, which holds |q| = 1 against integration error without
# changing the exact solution (Stevens et al. 2016, sec. 1.8). The Euler angles are outputs.
name: six_dof_quaternion
description: Nonlinear 6-DOF rigid-body model with Ixz and quaternion attitude, coefficients CD CL Cm CY Cl Cn
include: [six_dof_body.yaml, six_dof_gust_inputs.yaml]
states:
  q0: "-"
  q1: "-"
  q2: "-"
  q3: "-"
  north: m
  east: m
  h: m
constants:
  kq: {value: 1.0, unit: 1/s}
definitions:
  - gx = 2*g*(q1*q3 - q0*q2)
  - gy = 2*g*(q2*q3 + q0*q1)
  - gz = g*(q0^2 - q1^2 - q2^2 + q3^2)
  - qnorm = kq*(1 - (q0^2 + q1^2 + q2^2 + q3^2))
  - phi_q = atan2(2*(q0*q1 + q2*q3), 1 - 2*(q1^2 + q2^2))
  - theta_q = asin(2*(q0*q2 - q1*q3))
equations:
  - q0_dot = 0.5*(-p*q1 - q*q2 - r*q3) + qnorm*q0
  - q1_dot = 0.5*(p*q0 + r*q2 - q*q3) + qnorm*q1
  - q2_dot = 0.5*(q*q0 - r*q1 + p*q3) + qnorm*q2
  - q3_dot = 0.5*(r*q0 + q*q1 - p*q2) + qnorm*q3
  - north_dot = (q0^2 + q1^2 - q2^2 - q3^2)*u + 2*(q1*q2 - q0*q3)*v + 2*(q1*q3 + q0*q2)*w
  - east_dot = 2*(q1*q2 + q0*q3)*u + (q0^2 - q1^2 + q2^2 - q3^2)*v + 2*(q2*q3 - q0*q1)*w
  - h_dot = -(2*(q1*q3 - q0*q2)*u + 2*(q2*q3 + q0*q1)*v + (q0^2 - q1^2 - q2^2 + q3^2)*w)
outputs:
  phi: {unit: rad, equation: phi_q}
  theta: {unit: rad, equation: theta_q}
  psi: {unit: rad, equation: "atan2(2*(q0*q3 + q1*q2), 1 - 2*(q2^2 + q3^2))"}
  h: m
  gamma: {unit: rad, equation: "asin(h_dot/sqrt(north_dot^2 + east_dot^2 + h_dot^2))"}
  turn_rate: {unit: rad/s, equation: (q*sin(phi_q) + r*cos(phi_q))/cos(theta_q)}
  nz: {unit: "-", equation: -Z/(m*g)}
  # Mach number in the 1976 standard atmosphere at the altitude flown, as in six_dof.yaml.
  mach: {unit: "-", equation: V/speed_of_sound(h)}
  quaternion_norm: {unit: "-", equation: "sqrt(q0^2 + q1^2 + q2^2 + q3^2)"}

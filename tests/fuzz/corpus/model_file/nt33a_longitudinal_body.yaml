# Linear longitudinal small-perturbation model in body axes with trim angle of attack alpha0,
# states [u, w, q, theta] (the form of NASA CR-2144; datasets/reference/cr2144/README.md):
#   u' = Xu u + Xw w - W0 q - g cos(th0) theta + Xde de
#   (1 - Zwdot) w' = Zu u + Zw w + (U0 + Zq) q - g sin(th0) theta + Zde de
#   q' = Mu u + Mw w + Mq q + Mwdot w' + Mde de
# Parameter names are those of the derivative tables, so `flightid validate` matches them.
# Start values are handbook-like guesses about 30 % from the NT-33A values; Mwdot, Zwdot and
# Zq are fixed at the CR-2144 values (a 3-2-1-1 does not separate Mwdot from Mq).
name: nt33a_longitudinal_body
description: NT-33A linear longitudinal model, body axes (CR-2144 flight condition 1)
states:
  u: m/s
  w: m/s
  q: rad/s
  theta: rad
inputs:
  de: rad
parameters:
  Xu:    {value: -0.027, unit: 1/s}
  Xw:    {value: 0.057, unit: 1/s}
  Zu:    {value: -0.32, unit: 1/s}
  Zw:    {value: -0.66, unit: 1/s}
  Mu:    {value: 0.0014, unit: 1/(m*s)}
  Mw:    {value: -0.019, unit: 1/(m*s)}
  Mq:    {value: -0.9, unit: 1/s}
  Xde:   {value: 0.11, unit: m/s^2}
  Zde:   {value: -2.9, unit: m/s^2}
  Mde:   {value: -2.9, unit: 1/s^2}
  Mwdot: {value: -0.004987, unit: 1/m, free: false}
  Zwdot: {value: 0, unit: "-", free: false}
  Zq:    {value: 0, unit: m/s, free: false}
constants:
  V:      {value: 228.0, unit: ft/s}
  alpha0: {value: 2.20, unit: deg}
  gamma0: {value: 0, unit: deg}
  g:      {value: 9.80665, unit: m/s^2}
definitions:
  - U0 = V*cos(alpha0)
  - W0 = V*sin(alpha0)
  - theta0 = alpha0 + gamma0
  - w_rate = (Zu*u + Zw*w + (U0 + Zq)*q - g*sin(theta0)*theta + Zde*de)/(1 - Zwdot)
equations:
  - u_dot = Xu*u + Xw*w - W0*q - g*cos(theta0)*theta + Xde*de
  - w_dot = w_rate
  - q_dot = Mu*u + Mw*w + Mq*q + Mwdot*w_rate + Mde*de
  - theta_dot = q
outputs:
  u: m/s
  alpha: {unit: rad, equation: (U0*w - W0*u)/V^2}
  q: rad/s
  theta: rad
  az: {unit: m/s^2, equation: w_dot - U0*q + g*sin(theta0)*theta}

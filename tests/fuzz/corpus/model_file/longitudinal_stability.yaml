# Linear longitudinal small-perturbation model in stability axes, states [u/V, alpha, q, theta]
# (the descriptor form of the lecture notes; lib/flightid/models/linear_models.h):
#   V (u/V)' = V Xu (u/V) + Xa alpha - g cos(th0) theta + Xde de
#   (V - Zadot) alpha' = V Zu (u/V) + Za alpha + (V + Zq) q - g sin(th0) theta + Zde de
#   q' = V Mu (u/V) + Ma alpha + Mq q + Madot alpha' + Mde de,   theta' = q
# th0 = gamma0 in stability axes. Start values: the A-4D example's (datasets/aircraft/a4d).
name: longitudinal_stability
description: Linear longitudinal model, stability axes, dimensional derivatives
states: {u_over_V: "-", alpha: rad, q: rad/s, theta: rad}
inputs: {de: rad}
parameters:
  Xu:    {value: -0.0129, unit: 1/s}
  Xa:    {value: 0.0, unit: m/s^2}
  Zu:    {value: -0.104, unit: 1/s}
  Za:    {value: -158.2, unit: m/s^2}
  Zadot: {value: 0.0, unit: m/s, free: false}
  Zq:    {value: 0.0, unit: m/s, free: false}
  Mu:    {value: 0.0, unit: 1/(m*s)}
  Ma:    {value: -12.97, unit: 1/s^2}
  Madot: {value: -0.353, unit: 1/s}
  Mq:    {value: -1.071, unit: 1/s}
  Xde:   {value: 0.0, unit: m/s^2}
  Zde:   {value: -20.0, unit: m/s^2}
  Mde:   {value: -15.0, unit: 1/s^2}
constants:
  V:      {value: 634, unit: ft/s}
  gamma0: {value: 0, unit: deg}
  g:      {value: 9.80665, unit: m/s^2}
definitions:
  - alpha_rate = (V*Zu*u_over_V + Za*alpha + (V + Zq)*q - g*sin(gamma0)*theta + Zde*de)/(V - Zadot)
equations:
  - u_over_V_dot = (V*Xu*u_over_V + Xa*alpha - g*cos(gamma0)*theta + Xde*de)/V
  - alpha_dot = alpha_rate
  - q_dot = V*Mu*u_over_V + Ma*alpha + Mq*q + Madot*alpha_rate + Mde*de
  - theta_dot = q
outputs:
  u: {unit: m/s, equation: V*u_over_V}
  alpha: rad
  q: rad/s
  theta: rad
  az: {unit: m/s^2, equation: V*(alpha_dot - q) + g*sin(gamma0)*theta}

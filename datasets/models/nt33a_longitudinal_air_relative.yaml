# The NT-33A linear longitudinal model in body axes (nt33a_longitudinal_body.yaml, CR-2144 flight
# condition 1) with the aerodynamic forces and moments on the air-relative velocity: the
# derivatives multiply u - ug and w - wg, ug and wg the longitudinal and vertical gust velocities
# (body axes, positive along x and z; Etkin & Reid 1996, sec. 13.6):
#   u' = Xu (u - ug) + Xw (w - wg) - W0 q - g cos(th0) theta + Xde de
#   (1 - Zwdot) w' = Zu (u - ug) + Zw (w - wg) + (U0 + Zq) q - g sin(th0) theta + Zde de
#   q' = Mu (u - ug) + Mw (w - wg) + Mq q + Mwdot w' + Mde de
# Not a model by itself: the including file declares ug and wg, as inputs
# (nt33a_longitudinal_gust.yaml, which `flightid simulate` flies through Dryden turbulence) or
# from states of the Dryden forming filters (nt33a_longitudinal_dryden.yaml, which filter error
# fits). The outputs are inertial (alpha from the body velocities, az of the c.g.). Start values
# as in nt33a_longitudinal_body.yaml, about 30 % from the NT-33A values.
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
  - ua = u - ug
  - wa = w - wg
  - w_rate = (Zu*ua + Zw*wa + (U0 + Zq)*q - g*sin(theta0)*theta + Zde*de)/(1 - Zwdot)
equations:
  - u_dot = Xu*ua + Xw*wa - W0*q - g*cos(theta0)*theta + Xde*de
  - w_dot = w_rate
  - q_dot = Mu*ua + Mw*wa + Mq*q + Mwdot*w_rate + Mde*de
  - theta_dot = q
outputs:
  u: m/s
  alpha: {unit: rad, equation: (U0*w - W0*u)/V^2}
  q: rad/s
  theta: rad
  az: {unit: m/s^2, equation: w_dot - U0*q + g*sin(theta0)*theta}

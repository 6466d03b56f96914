# The relaxed-static-stability fighter of rss_short_period_dynamics.yaml (open-loop roots +0.7321
# and -2.7321 1/s) under its stabilizing flight control law, which is part of the model: the
# elevator command feeds back the vertical velocity (angle of attack) and the pitch rate,
#   de_command = Kw w + Kq q + de_pilot,   Kw = 1/300 s/m (Kalpha = U0 Kw = 0.5 rad/rad),
#                                          Kq = 0.15 s,
# and a first-order actuator moves the elevator, de' = (de_command - de)/tau, with the 20.2 rad/s
# of the F-16 elevator actuator (Stevens & Lewis, "Aircraft Control and Simulation"). Both gains
# are positive because Mde < 0 (trailing edge down gives nose down). The pilot input de_pilot is
# the measured input; de is a state and an output (the recorded surface position).
# Closed-loop poles with the true parameters: -1.879 +- 1.710j 1/s (wn 2.54 rad/s, zeta 0.74)
# and the actuator at -18.44 1/s (flightid linearize --state_space, then flightid modes).
# The parameter values are the start values of a fit: handbook-like numbers of a conventional,
# statically stable fighter (Ma = U0 Mw = -3 1/s^2); the gains are fixed, as they are known.
name: closed_loop_short_period
description: Unstable short period (Ma > 0) with alpha and pitch-rate feedback and an actuator
include: rss_short_period_dynamics.yaml
states:
  de: rad
inputs:
  de_pilot: rad
parameters:
  Zw:  {value: -1.2, unit: 1/s}
  Zde: {value: -20.0, unit: m/s^2}
  Mw:  {value: -0.02, unit: 1/(m*s)}
  Mq:  {value: -1.5, unit: 1/s}
  Mde: {value: -10.0, unit: 1/s^2}
  Kw:  {value: 0.0033333333333333335, unit: s/m, free: false}
  Kq:  {value: 0.15, unit: s, free: false}
constants:
  tau: {value: 0.0495, unit: s}
definitions:
  - de_command = Kw*w + Kq*q + de_pilot
equations:
  - de_dot = (de_command - de)/tau
outputs:
  de: rad

# The flight control law and actuator of closed_loop_short_period.yaml around the unstable
# airframe of rss_short_period_dynamics.yaml (open-loop roots +0.7321 and -2.7321 1/s), with
# white process noise on the two airframe state equations, the model of the filter-error method
# (Maine & Iliff, NASA RP-1168, ch. 7; Jategaonkar 2015, sec. 5.2):
#   w' = Zw w + U0 q + Zde de + nw,   q' = Mw w + Mq q + Mde de + nq,
# nw and nq inputs that `flightid simulate` fills with independent samples, held over each
# sample step (interpolation: zoh), so that they act as continuous white noise of intensity
# F^2 = sigma^2 dt (datasets/flights/closed-loop-unstable-process-noise/maneuver.yaml). What
# `flightid simulate` flies; the fit uses the bare airframe (rss_short_period_airframe.yaml).
name: closed_loop_short_period_process_noise
description: Unstable short period under feedback, white process noise on w and q
states:
  w: m/s
  q: rad/s
  de: rad
inputs:
  de_pilot: rad
  nw: m/s^2
  nq: rad/s^2
parameters:
  Zw:  {value: -1.2, unit: 1/s}
  Zde: {value: -20.0, unit: m/s^2}
  Mw:  {value: -0.02, unit: 1/(m*s)}
  Mq:  {value: -1.5, unit: 1/s}
  Mde: {value: -10.0, unit: 1/s^2}
  Kw:  {value: 0.0033333333333333335, unit: s/m, free: false}
  Kq:  {value: 0.15, unit: s, free: false}
constants:
  U0: {value: 150, unit: m/s}
  tau: {value: 0.0495, unit: s}
definitions:
  - de_command = Kw*w + Kq*q + de_pilot
equations:
  - w_dot = Zw*w + U0*q + Zde*de + nw
  - q_dot = Mw*w + Mq*q + Mde*de + nq
  - de_dot = (de_command - de)/tau
outputs:
  w: m/s
  q: rad/s
  de: rad

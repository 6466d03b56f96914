# The bare airframe of the relaxed-static-stability fighter (rss_short_period_dynamics.yaml),
# driven by the measured elevator deflection de: the model a user writes to identify the
# aircraft from the surface position, leaving the flight control system out. In closed-loop data
# de = Kw w + Kq q + de_pilot (filtered by the actuator) is correlated with the states.
# The start values are handbook-like numbers of a conventional, statically stable fighter
# (Ma = U0 Mw = -3 1/s^2; roots -1.35 +- 1.73j 1/s), chosen, as in closed_loop_short_period.yaml.
# The truth (datasets/aircraft/rss-fighter) is unstable: Ma = +3 1/s^2, a root at +0.7321 1/s.
name: rss_short_period_airframe
description: Short period of an unstable airframe (Ma > 0) driven by the measured elevator
include: rss_short_period_dynamics.yaml
inputs:
  de: rad
parameters:
  Zw:  {value: -1.2, unit: 1/s}
  Zde: {value: -20.0, unit: m/s^2}
  Mw:  {value: -0.02, unit: 1/(m*s)}
  Mq:  {value: -1.5, unit: 1/s}
  Mde: {value: -10.0, unit: 1/s^2}

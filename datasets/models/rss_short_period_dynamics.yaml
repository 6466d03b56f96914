# The short period of a relaxed-static-stability fighter in body axes, states [w, q] (the
# perturbation vertical velocity and the pitch rate about a level trim with alpha0 = 0, so
# U0 = V and alpha = w/U0):
#   w' = Zw w + U0 q + Zde de
#   q' = Mw w + Mq q + Mde de
# the short-period rows of nt33a_longitudinal_body.yaml with Zq = Zwdot = Mwdot = 0 and the speed
# and attitude terms dropped. Not a model by itself: the including file declares the parameters
# (their start values) and where the elevator deflection de comes from — a measured input
# (rss_short_period_airframe*.yaml) or the flight control system's actuator
# (closed_loop_short_period.yaml). The truth is datasets/aircraft/rss-fighter/derivatives.csv:
# Ma = U0 Mw = +3 1/s^2, open-loop roots +0.7321 and -2.7321 1/s.
states:
  w: m/s
  q: rad/s
constants:
  U0: {value: 150, unit: m/s}
equations:
  - w_dot = Zw*w + U0*q + Zde*de
  - q_dot = Mw*w + Mq*q + Mde*de
outputs:
  w: m/s
  q: rad/s

# The trap of an unstable aircraft flown in closed loop (README.md): the bare airframe
# (rss_short_period_airframe.yaml, states w q) driven by the measured elevator of the
# closed-loop 3-2-1-1 (datasets/flights/closed-loop-unstable), from handbook start values of a
# stable fighter. Zw, Zde, Mw, Mq, Mde are free. The aircraft is trimmed before the maneuver, so
# the perturbation states start at zero.
model: ../../models/rss_short_period_airframe.yaml
time: time_s
data:
  - name: 3211
    file: ../../flights/closed-loop-unstable/log.csv
    initial_state: {w: 0, q: 0}
channels:
  de: {column: elevator_deg, unit: deg}
  w:  w_mps
  q:  {column: q_dps, unit: deg/s}
fit:
  method: output_error
  outputs: [w, q]

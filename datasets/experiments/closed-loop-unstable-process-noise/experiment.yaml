# The unstable airframe of ../closed-loop-unstable flown under its control law with white process
# noise on w and q (datasets/flights/closed-loop-unstable-process-noise; README.md here): the bare
# airframe (rss_short_period_airframe.yaml, states w q) driven by the measured elevator, from the
# handbook start values of a stable fighter. Zw, Zde, Mw, Mq, Mde are free. No output-error path
# flies this record: the default fit ends in filter error with process noise on w and q.
model: ../../models/rss_short_period_airframe.yaml
time: time_s
data:
  - name: 3211
    file: ../../flights/closed-loop-unstable-process-noise/log.csv
    initial_state: {w: 0, q: 0}
channels:
  de: {column: elevator_deg, unit: deg}
  w:  w_mps
  q:  {column: q_dps, unit: deg/s}
fit:
  method: output_error
  outputs: [w, q]

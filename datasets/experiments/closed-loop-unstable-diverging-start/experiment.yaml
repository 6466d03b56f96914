# The closed-loop-unstable experiment (../closed-loop-unstable/README.md) from start values that
# know the airframe is unstable (rss_short_period_airframe_unstable_start.yaml: each derivative
# 30 % above the truth, open-loop root +0.6748 1/s): the start model, flown by the measured
# elevator without the controller's feedback, runs away from the data.
model: ../../models/rss_short_period_airframe_unstable_start.yaml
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

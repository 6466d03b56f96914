# Stepwise regression of the short-period model's terms on the flight of maneuver.yaml (the log is
# written by the test into the build folder and named here relative to this file's copy there).
model: ../../../datasets/models/short_period_bias.yaml
time: time_s
data:
  - {name: multisine, file: log.csv}
channels:
  de:    {column: de_deg, unit: deg}
  alpha: {column: alpha_deg, unit: deg}
  q:     {column: q_dps, unit: deg/s}
fit:
  method: stepwise_regression
  f_in: 12
  f_out: 12
  outputs: [alpha, q]

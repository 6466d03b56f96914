# A short-period flight for the stepwise-regression command test (tests/apps/CMakeLists.txt):
# the ATTAS-like short-period model with its bias terms, a multisine on the elevator.
model: ../../../datasets/models/short_period_bias.yaml
duration: 30
sample_rate: 50
inputs:
  de: {signal: multisine, f0: 0.1, f1: 1.5, duration: 30, amplitude: 1.0, unit: deg}
channels:
  de:    {column: de_deg, unit: deg, noise: 0.005}
  alpha: {column: alpha_deg, unit: deg, noise: 0.01}
  q:     {column: q_dps, unit: deg/s, noise: 0.01}

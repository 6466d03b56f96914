# The peer comparison's second case (bench/peer/compare.py): the NT-33A linear longitudinal
# model (CR-2144 flight condition 1) flown for 60 s at 100 Hz, 6000 samples, by an elevator
# 3-2-1-1 and a 6 s pulse, four outputs recorded with flight-test-instrument noise. The size of
# the identification issue's headline case (6000 samples, 4 outputs, 10 derivatives, start
# values 30 % off); compare.py simulates the log with `flightid simulate --seed=2026`.
model: ../../../datasets/models/nt33a_longitudinal_body.yaml
truth: ../../../datasets/aircraft/nt33a/derivatives.csv
duration: 59.99
sample_rate: 100
inputs:
  de: {signal: 3211, start: 2.0, time_unit: 1.0, amplitude: 1.5, unit: deg}
channels:
  de:    {column: elevator_deg, unit: deg}
  u:     {column: u_mps, unit: m/s, noise: 0.1}
  alpha: {column: alpha_deg, unit: deg, noise: 0.05}
  q:     {column: q_dps, unit: deg/s, noise: 0.05}
  theta: {column: theta_deg, unit: deg, noise: 0.05}

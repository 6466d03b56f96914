# NT-33A (CR-2144 flight condition 1) flown by its linear longitudinal model: an elevator 3-2-1-1
# with the time unit 1.6/wn of the short period (wn = 1.59 rad/s: 1.0 s), then a 6 s elevator
# pulse for the phugoid (speed derivatives). Sensor noise at flight-test-instrument levels.
model: ../../models/nt33a_longitudinal_body.yaml
truth: ../../aircraft/nt33a/derivatives.csv
duration: 60
sample_rate: 25
inputs:
  de: {signal: 3211, start: 2.0, time_unit: 1.0, amplitude: 1.5, unit: deg}
channels:
  de:    {column: elevator_deg, unit: deg, noise: 0.005}
  u:     {column: u_mps, unit: m/s, noise: 0.1}
  alpha: {column: alpha_deg, unit: deg, noise: 0.05}
  q:     {column: q_dps, unit: deg/s, noise: 0.05}
  theta: {column: theta_deg, unit: deg, noise: 0.05}
  az:    {column: az_mps2, unit: m/s^2, noise: 0.05}

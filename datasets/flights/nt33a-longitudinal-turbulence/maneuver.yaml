# NT-33A (CR-2144 flight condition 1) flown by its linear longitudinal model with gust inputs
# (datasets/models/nt33a_longitudinal_gust.yaml) through moderate Dryden turbulence
# (MIL-F-8785C low altitude, h = 50 m: sigma_w = 1.54 m/s, sigma_u = 2.46 m/s, Lw = 50 m,
# Lu = 202 m): an elevator 3-2-1-1 with the time unit 1.6/wn of the short period (1.0 s), 60 s
# at 25 Hz, sensor noise at flight-test-instrument levels. The gusts are not recorded: output
# error takes them for measurement noise, filter error estimates them
# (datasets/experiments/nt33a-longitudinal-turbulence). Regenerate with the command in
# log.truth.csv.
model: ../../models/nt33a_longitudinal_gust.yaml
truth: ../../aircraft/nt33a/derivatives.csv
duration: 60
sample_rate: 25
turbulence:
  intensity: moderate
  altitude: 50
  airspeed: 69.4944
  inputs: {u: ug, w: wg}
inputs:
  de: {signal: 3211, start: 2.0, time_unit: 1.0, amplitude: 1.5, unit: deg}
channels:
  de:    {column: elevator_deg, unit: deg, noise: 0.005}
  u:     {column: u_mps, unit: m/s, noise: 0.1}
  alpha: {column: alpha_deg, unit: deg, noise: 0.05}
  q:     {column: q_dps, unit: deg/s, noise: 0.05}
  theta: {column: theta_deg, unit: deg, noise: 0.05}
  az:    {column: az_mps2, unit: m/s^2, noise: 0.05}

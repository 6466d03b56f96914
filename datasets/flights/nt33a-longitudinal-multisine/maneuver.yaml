# NT-33A (CR-2144 flight condition 1) flown by its linear longitudinal model with an elevator
# multisine: Schroeder-phased harmonics of 1/40 Hz from 0.05 to 1.5 Hz (covering the phugoid and
# the short period), 1 deg. Used by `flightid demo` as the maneuver the fit did not see.
model: ../../models/nt33a_longitudinal_body.yaml
truth: ../../aircraft/nt33a/derivatives.csv
duration: 40
sample_rate: 25
inputs:
  de: {signal: multisine, start: 0, f0: 0.05, f1: 1.5, duration: 40, amplitude: 1.0, unit: deg}
channels:
  de:    {column: elevator_deg, unit: deg, noise: 0.005}
  u:     {column: u_mps, unit: m/s, noise: 0.1}
  alpha: {column: alpha_deg, unit: deg, noise: 0.05}
  q:     {column: q_dps, unit: deg/s, noise: 0.05}
  theta: {column: theta_deg, unit: deg, noise: 0.05}
  az:    {column: az_mps2, unit: m/s^2, noise: 0.05}

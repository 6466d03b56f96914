# NT-33A (CR-2144 flight condition 1) flown by its linear lateral model: an aileron doublet
# (1 s half-period, for roll) and a rudder doublet (2.5 s, near the Dutch roll's 5.6 s period).
model: ../../models/nt33a_lateral_body_primed.yaml
truth: ../../aircraft/nt33a/derivatives.csv
duration: 40
sample_rate: 25
inputs:
  da: {signal: doublet, start: 2.0, time_unit: 1.0, amplitude: 2.0, unit: deg}
  dr: {signal: doublet, start: 12.0, time_unit: 2.5, amplitude: 3.0, unit: deg}
channels:
  da:   {column: aileron_deg, unit: deg, noise: 0.005}
  dr:   {column: rudder_deg, unit: deg, noise: 0.005}
  beta: {column: beta_deg, unit: deg, noise: 0.05}
  p:    {column: p_dps, unit: deg/s, noise: 0.05}
  r:    {column: r_dps, unit: deg/s, noise: 0.05}
  phi:  {column: phi_deg, unit: deg, noise: 0.05}
  ay:   {column: ay_mps2, unit: m/s^2, noise: 0.03}

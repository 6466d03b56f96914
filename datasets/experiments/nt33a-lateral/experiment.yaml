# Output-error fit of the NT-33A linear lateral model (12 free primed derivatives) to the bundled
# aileron and rudder doublets (datasets/flights/nt33a-lateral-doublets).
model: ../../models/nt33a_lateral_body_primed.yaml
time: time_s
data:
  - name: doublets
    file: ../../flights/nt33a-lateral-doublets/log.csv
    initial_state: {beta: 0, p: 0, r: 0, phi: 0}
channels:
  da:   {column: aileron_deg, unit: deg}
  dr:   {column: rudder_deg, unit: deg}
  beta: {column: beta_deg, unit: deg}
  p:    {column: p_dps, unit: deg/s}
  r:    {column: r_dps, unit: deg/s}
  phi:  {column: phi_deg, unit: deg}
  ay:   ay_mps2
fit:
  method: output_error
  outputs: [beta, p, r, phi, ay]

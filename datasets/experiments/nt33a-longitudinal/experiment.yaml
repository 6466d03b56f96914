# Output-error fit of the NT-33A linear longitudinal model (10 free derivatives) to the bundled
# flight-test-like 3-2-1-1 (datasets/flights/nt33a-longitudinal-3211). The aircraft is trimmed
# before the maneuver, so the perturbation states start at zero.
model: ../../models/nt33a_longitudinal_body.yaml
time: time_s
data:
  - name: 3211
    file: ../../flights/nt33a-longitudinal-3211/log.csv
    initial_state: {u: 0, w: 0, q: 0, theta: 0}
channels:
  de:    {column: elevator_deg, unit: deg}
  u:     u_mps
  alpha: {column: alpha_deg, unit: deg}
  q:     {column: q_dps, unit: deg/s}
  theta: {column: theta_deg, unit: deg}
  az:    az_mps2
fit:
  method: output_error
  outputs: [u, alpha, q, theta, az]

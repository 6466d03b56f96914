# The NT-33A longitudinal model against the bundled elevator multisine
# (datasets/flights/nt33a-longitudinal-multisine): the maneuver `flightid demo` predicts with
# the parameters fitted to the 3-2-1-1.
model: ../../models/nt33a_longitudinal_body.yaml
time: time_s
data:
  - name: multisine
    file: ../../flights/nt33a-longitudinal-multisine/log.csv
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

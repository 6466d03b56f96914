# Frequency-domain output error of the NT-33A linear longitudinal model (10 free derivatives)
# on the bundled elevator multisine (datasets/flights/nt33a-longitudinal-multisine), over the
# band the multisine excites: 0.05-1.5 Hz at the record's resolution 1/T. `flightid fit` with
# --recursive replays the real-time frequency-domain equation error on the same band;
# `flightid frequency-response` takes the band from here.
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
  method: frequency_output_error
  outputs: [u, alpha, q, theta, az]
  band: [0.05, 1.5]

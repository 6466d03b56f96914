# Output-error fit of the peer comparison's second case (maneuver.yaml beside this file): the
# NT-33A linear longitudinal model, 10 free derivatives from the model file's start values
# (about 30 % off), 4 outputs, 6000 samples. compare.py first writes log.csv here (git ignores
# it) with `flightid simulate --maneuver=maneuver.yaml --seed=2026`.
model: ../../../datasets/models/nt33a_longitudinal_body.yaml
time: time_s
data:
  - name: 3211
    file: log.csv
    initial_state: {u: 0, w: 0, q: 0, theta: 0}
channels:
  de:    {column: elevator_deg, unit: deg}
  u:     u_mps
  alpha: {column: alpha_deg, unit: deg}
  q:     {column: q_dps, unit: deg/s}
  theta: {column: theta_deg, unit: deg}
fit:
  method: output_error
  outputs: [u, alpha, q, theta]

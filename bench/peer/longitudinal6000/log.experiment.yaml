# Experiment of the simulated flight /work/main/bench/peer/longitudinal6000/log.csv (flightid simulate, maneuver /work/main/bench/peer/longitudinal6000/maneuver.yaml): the maneuver's channels, its model and initial state.
model: ../../../datasets/models/nt33a_longitudinal_body.yaml
time: time_s
data:
  - name: log
    file: log.csv
    initial_state: {u: 0, w: 0, q: 0, theta: 0}
channels:
  de: {column: elevator_deg, unit: deg}
  u: {column: u_mps, unit: m/s}
  alpha: {column: alpha_deg, unit: deg}
  q: {column: q_dps, unit: deg/s}
  theta: {column: theta_deg, unit: deg}
fit:
  method: output_error
  outputs: [u, alpha, q, theta]
  interpolation: linear

# Flight-path reconstruction of the simulated flight datasets/flights/fpr-six-dof: the kinematic
# model (datasets/models/flight_path_reconstruction.yaml) integrates the recorded accelerometers
# and rate gyros and is fitted by output error to the recorded airspeed, vane angles, attitude and
# altitude. Estimated: the six IMU biases, the bias and scale factor of each vane, the vanes'
# delays (time shifts of the alpha and beta channels; a sensor lagging by tau has shift -tau) and
# the initial states; the boom position is known. `flightid reconstruct` writes the corrected
# log. The planted errors (the maneuver file) are recovered within 3 sigma
# (tests/pipeline/reconstruct_pipeline_test.cc).
model: ../../models/flight_path_reconstruction.yaml
time: time_s
data:
  - name: multisines
    file: ../../flights/fpr-six-dof/log.csv
channels:
  ax: ax_mps2
  ay: ay_mps2
  az: az_mps2
  p: {column: p_dps, unit: deg/s}
  q: {column: q_dps, unit: deg/s}
  r: {column: r_dps, unit: deg/s}
  V: tas_mps
  alpha: {column: alpha_deg, unit: deg, shift: {start: 0, bounds: [-0.3, 0.3]}}
  beta: {column: beta_deg, unit: deg, shift: {start: 0, bounds: [-0.3, 0.3]}}
  phi: {column: phi_deg, unit: deg}
  theta: {column: theta_deg, unit: deg}
  psi: {column: psi_deg, unit: deg}
  h: h_m
  # The body-axis velocity where the integration starts, from the air data (still air).
  u: {expression: "tas_mps*cos(alpha_deg*0.017453292519943295)*cos(beta_deg*0.017453292519943295)"}
  v: {expression: "tas_mps*sin(beta_deg*0.017453292519943295)"}
  w: {expression: "tas_mps*sin(alpha_deg*0.017453292519943295)*cos(beta_deg*0.017453292519943295)"}
parameters:
  x_alpha: 6.5
  z_alpha: 0.3
  x_beta: 6.5
  z_beta: 0.3
fit:
  method: flight_path_reconstruction
  outputs: [V, alpha, beta, phi, theta, psi, h]
  initial_state: estimate

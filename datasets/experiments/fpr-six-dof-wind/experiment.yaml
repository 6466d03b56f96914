# Flight-path reconstruction with the wind estimated: the experiment fpr-six-dof on the flight
# datasets/flights/fpr-six-dof-wind (the same jet, multisines and sensor errors in a constant
# wind of 5 m/s north, -3 m/s east), with the GPS velocity in NED axes fitted as well, which
# makes a constant wind observable (datasets/models/flight_path_reconstruction.yaml). Estimated:
# the sensor errors of fpr-six-dof, the vanes' delays, the initial states and the three wind
# components (the air's velocity in NED axes). The planted wind and sensor errors are recovered
# within 3 sigma (tests/pipeline/reconstruct_pipeline_test.cc).
#   flightid reconstruct datasets/experiments/fpr-six-dof-wind/experiment.yaml --out=DIR
model: ../../models/flight_path_reconstruction.yaml
time: time_s
data:
  - name: multisines
    file: ../../flights/fpr-six-dof-wind/log.csv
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
  v_north: vn_mps
  v_east: ve_mps
  v_down: vd_mps
  # The body-axis velocity where the integration starts, from the air data (the start value of
  # the wind is 0).
  u: {expression: "tas_mps*cos(alpha_deg*0.017453292519943295)*cos(beta_deg*0.017453292519943295)"}
  v: {expression: "tas_mps*sin(beta_deg*0.017453292519943295)"}
  w: {expression: "tas_mps*sin(alpha_deg*0.017453292519943295)*cos(beta_deg*0.017453292519943295)"}
parameters:
  x_alpha: 6.5
  z_alpha: 0.3
  x_beta: 6.5
  z_beta: 0.3
  wind_north: {value: 0, free: true}
  wind_east: {value: 0, free: true}
  wind_down: {value: 0, free: true}
fit:
  method: flight_path_reconstruction
  outputs: [V, alpha, beta, phi, theta, psi, h, v_north, v_east, v_down]
  initial_state: estimate

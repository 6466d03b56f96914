# Filter-error fit of the 22 aerodynamic coefficients of the nonlinear 6-DOF model to the bundled
# flight in light Dryden turbulence (datasets/flights/six-dof-turbulence; the gusts were not
# recorded). The model carries the gusts as the states of the MIL-F-8785C Dryden forming filters
# the flight was flown through (datasets/models/six_dof_dryden.yaml), driven by the process noise
# that filter error estimates with the coefficients: F_ug, F_vg1, F_wg1 and F_pg (truth 0.81808,
# 0.57847, 0.64461 m/s^1.5 and 0.078482 rad/s^1.5). The aircraft starts from its trim (the
# maneuver's initial state); the gusts at t = 0 are a draw from their stationary distribution,
# so the eight gust states start at estimated values (fit: initial_state: estimate; the
# aircraft's states given here are not estimated). The alpha and beta vanes lag 40 ms (the
# sensor's calibration, in the flight's truth table): shifted back, because at filter error's
# Cramer-Rao bounds the lag is no longer negligible. The outputs and biases are those of the
# output-error experiment (datasets/experiments/six-dof-turbulence), which takes the turbulence
# for measurement noise (tests/identify/turbulence_fit_test.cc).
model: ../../models/six_dof_dryden.yaml
time: time_s
data:
  - name: multisines
    file: ../../flights/six-dof-turbulence/log.csv
    initial_state: {u: 104.5391897708606, v: 0, w: 5.2313193414274721, p: 0, q: 0, r: 0,
                    phi: 0, theta: 0.05, psi: 0, north: 0, east: 0, h: 150}
channels:
  de: {column: elevator_deg, unit: deg}
  da: {column: aileron_deg, unit: deg}
  dr: {column: rudder_deg, unit: deg}
  FE: {expression: "7999.9963380367772 + 0*elevator_deg"}
  dT: {expression: "0*elevator_deg"}
  V: {column: tas_kt, unit: kt}
  alpha: {column: alpha_deg, unit: deg, shift: -0.04}
  beta: {column: beta_deg, unit: deg, shift: -0.04}
  p: {column: p_dps, unit: deg/s}
  q: {column: q_dps, unit: deg/s}
  r: {column: r_dps, unit: deg/s}
  phi: {column: phi_deg, unit: deg}
  theta: {column: theta_deg, unit: deg}
fit:
  method: filter_error
  outputs: [V, alpha, beta, p, q, r, phi, theta]
  biases: [alpha, p, q, r, V]
  initial_state: estimate
  process_noise: [ug, vg1, wg1, pg]

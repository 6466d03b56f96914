# Output-error fit of the 22 aerodynamic coefficients of the nonlinear 6-DOF model to the bundled
# flight in light Dryden turbulence (datasets/flights/six-dof-turbulence). The gusts are not
# measured, so the model flies in still air (the gust inputs are 0) and output error, which
# assumes no process noise, sees the turbulence as colored residuals: its Cramer-Rao bounds then
# understate the errors many times over, and the standard errors corrected for colored residuals
# (Morelli & Klein 1997) are the ones to read (tests/identify/turbulence_fit_test.cc). The
# aircraft starts from its trim; thrust and throttle are constant.
model: ../../models/six_dof.yaml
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
  ug: {expression: "0*elevator_deg"}
  vg: {expression: "0*elevator_deg"}
  wg: {expression: "0*elevator_deg"}
  pg: {expression: "0*elevator_deg"}
  qg: {expression: "0*elevator_deg"}
  rg: {expression: "0*elevator_deg"}
  V: {column: tas_kt, unit: kt}
  alpha: {column: alpha_deg, unit: deg}
  beta: {column: beta_deg, unit: deg}
  p: {column: p_dps, unit: deg/s}
  q: {column: q_dps, unit: deg/s}
  r: {column: r_dps, unit: deg/s}
  phi: {column: phi_deg, unit: deg}
  theta: {column: theta_deg, unit: deg}
fit:
  method: output_error
  outputs: [V, alpha, beta, p, q, r, phi, theta]
  biases: [alpha, p, q, r, V]

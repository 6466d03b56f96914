# A flight for flight-path reconstruction: the nonlinear 6-DOF business jet with its vanes on a
# nose boom (datasets/models/six_dof_nose_boom.yaml: 6.5 m ahead of and 0.3 m below the c.g.)
# flown from its trim at V = 104.67 m/s, alpha = theta = 0.05 rad in still air with orthogonal
# multisines on elevator, aileron and rudder, recorded by sensors that carry known errors:
#   accelerometers (at the c.g.)  biases ax 0.05, ay -0.03, az 0.08 m/s^2
#   rate gyros                    biases p 0.2, q -0.15, r 0.1 deg/s
#   alpha vane                    bias 0.5 deg, scale factor +4 %, delay 50 ms
#   beta vane                     bias -0.4 deg, scale factor -3 %, delay 50 ms
# and the airspeed, attitude and altitude without systematic errors. The experiment
# datasets/experiments/fpr-six-dof recovers them with `flightid reconstruct` (Jategaonkar 2015,
# ch. 10). Regenerate with the command in log.truth.csv.
model: ../../models/six_dof_nose_boom.yaml
duration: 30
sample_rate: 50
initial_state: {u: 104.5391897708606, w: 5.2313193414274721, theta: 0.05, h: 1000}
inputs:
  de: {signal: multisine, start: 2, f0: 0.1, f1: 1.5, duration: 26, harmonic_offset: 2,
       harmonic_stride: 3, phases: minimized, limit: 2, unit: deg, offset: -1.1459154}
  da: {signal: multisine, start: 2, f0: 0.1, f1: 1.5, duration: 26, harmonic_offset: 3,
       harmonic_stride: 3, phases: minimized, limit: 4, unit: deg}
  dr: {signal: multisine, start: 2, f0: 0.1, f1: 1.5, duration: 26, harmonic_offset: 4,
       harmonic_stride: 3, phases: minimized, limit: 4, unit: deg}
  FE: {signal: step, start: 0, amplitude: 7999.9963380367772, unit: N}
envelope: {alpha: [-0.2, 0.35], beta: [-0.2, 0.2], V: [80, 130]}
channels:
  de:         {column: elevator_deg, unit: deg, noise: 0.01}
  ax:         {column: ax_mps2, unit: m/s^2, noise: 0.002, bias: 0.05}
  ay:         {column: ay_mps2, unit: m/s^2, noise: 0.002, bias: -0.03}
  az:         {column: az_mps2, unit: m/s^2, noise: 0.002, bias: 0.08}
  p:          {column: p_dps, unit: deg/s, noise: 0.005, bias: 0.2}
  q:          {column: q_dps, unit: deg/s, noise: 0.005, bias: -0.15}
  r:          {column: r_dps, unit: deg/s, noise: 0.005, bias: 0.1}
  V:          {column: tas_mps, unit: m/s, noise: 0.1}
  alpha_boom: {column: alpha_deg, unit: deg, noise: 0.05, bias: 0.5, scale: 0.04, delay: 0.05}
  beta_boom:  {column: beta_deg, unit: deg, noise: 0.05, bias: -0.4, scale: -0.03, delay: 0.05}
  phi:        {column: phi_deg, unit: deg, noise: 0.05}
  theta:      {column: theta_deg, unit: deg, noise: 0.05}
  psi:        {column: psi_deg, unit: deg, noise: 0.05}
  h:          {column: h_m, unit: m, noise: 0.5}

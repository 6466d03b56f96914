# The nonlinear 6-DOF business-jet model (datasets/models/six_dof.yaml) flown from its trim at
# V = 104.67 m/s, alpha = theta = 0.05 rad (flightid trim, README "Forward simulation") through
# light low-altitude Dryden turbulence (MIL-F-8785C, h = 150 m) with orthogonal multisines of
# minimized peak factor on elevator, aileron and rudder (harmonics of 1/20 Hz from 0.1 to 1.5 Hz,
# every third to each), integrated by the adaptive Dormand-Prince pair. The accelerometers sit
# 1.6 m ahead of, 0.2 m right of and 0.4 m above the c.g.; the recorder quantizes and lags as a
# real one does. Regenerate with the command in log.truth.csv.
model: ../../models/six_dof.yaml
duration: 30
sample_rate: 50
integrator: {method: rk45, relative_tolerance: 1e-9, absolute_tolerance: 1e-9}
initial_state: {u: 104.5391897708606, w: 5.2313193414274721, theta: 0.05, h: 150}
turbulence:
  intensity: light
  altitude: 150
  airspeed: 104.67
  span: 14.5
  inputs: {u: ug, v: vg, w: wg, p: pg, q: qg, r: rg}
inputs:
  de: {signal: multisine, start: 5, f0: 0.1, f1: 1.5, duration: 20, harmonic_offset: 2,
       harmonic_stride: 3, phases: minimized, limit: 1.5, unit: deg,
       offset: -1.1459154}
  da: {signal: multisine, start: 5, f0: 0.1, f1: 1.5, duration: 20, harmonic_offset: 3,
       harmonic_stride: 3, phases: minimized, limit: 3, unit: deg}
  dr: {signal: multisine, start: 5, f0: 0.1, f1: 1.5, duration: 20, harmonic_offset: 4,
       harmonic_stride: 3, phases: minimized, limit: 3, unit: deg}
  FE: {signal: step, start: 0, amplitude: 7999.9963380367772, unit: N}
envelope: {alpha: [-0.2, 0.35], beta: [-0.2, 0.2], V: [80, 130]}
channels:
  de:    {column: elevator_deg, unit: deg, noise: 0.01, resolution: 0.01}
  da:    {column: aileron_deg, unit: deg, noise: 0.01, resolution: 0.01}
  dr:    {column: rudder_deg, unit: deg, noise: 0.01, resolution: 0.01}
  V:     {column: tas_kt, unit: kt, noise: 0.2, bias: 0.5}
  alpha: {column: alpha_deg, unit: deg, noise: 0.1, bias: 0.2, delay: 0.04}
  beta:  {column: beta_deg, unit: deg, noise: 0.1, delay: 0.04}
  p:     {column: p_dps, unit: deg/s, noise: 0.05, bias: 0.03}
  q:     {column: q_dps, unit: deg/s, noise: 0.05, bias: -0.02}
  r:     {column: r_dps, unit: deg/s, noise: 0.05, bias: 0.01}
  phi:   {column: phi_deg, unit: deg, noise: 0.05}
  theta: {column: theta_deg, unit: deg, noise: 0.05}
  ax:    {column: ax_g, unit: g, noise: 0.002, at: [1.6, 0.2, -0.4]}
  ay:    {column: ay_g, unit: g, noise: 0.002, at: [1.6, 0.2, -0.4]}
  az:    {column: az_g, unit: g, noise: 0.004, at: [1.6, 0.2, -0.4], resolution: 0.001}

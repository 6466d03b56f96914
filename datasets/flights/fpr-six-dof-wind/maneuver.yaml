# The flight of datasets/flights/fpr-six-dof (the nose-boom business jet, the same multisines and
# the same planted sensor errors) in a constant wind of 5 m/s from the south and 3 m/s from the
# east (the air moves north at 5 m/s and east at -3 m/s; NED, no vertical wind), with a GPS
# receiver recording the inertial velocity in NED axes (noise 0.05 m/s). For a flight-path
# reconstruction with the wind estimated (datasets/experiments/fpr-six-dof-wind).
#
# The wind is planted exactly, though the simulated model flies in still air: over a flat,
# non-rotating Earth the aerodynamic forces and moments depend on the air-relative motion only,
# and a constant wind W adds a constant to the inertial velocity, so an aircraft flown through
# the same inputs from the same air-relative trim in a uniform constant wind has the same
# air-relative velocity, rates, attitude, specific force and (with no vertical wind) altitude
# history as in still air, and an inertial velocity larger by W (the Galilean invariance of the
# equations of motion in a uniform steady wind). So every channel is that of the still-air
# flight and the GPS velocity is the still-air one plus W: the bias of v_north and v_east.
# Regenerate with the command in log.truth.csv.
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
  v_north:    {column: vn_mps, unit: m/s, noise: 0.05, bias: 5}
  v_east:     {column: ve_mps, unit: m/s, noise: 0.05, bias: -3}
  v_down:     {column: vd_mps, unit: m/s, noise: 0.05}

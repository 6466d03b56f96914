# The peer comparison's third case (bench/peer/compare.py): the flight of the benchmarks'
# point-mass case (bench/point_mass_case.h, PointMass600, made there by MakeSyntheticExperiment
# of lib/flightid/identify/synthetic_experiment.cc) as a maneuver file. The nonlinear
# longitudinal point-mass model with its file's (trimming) coefficients as the truth, 60 s at
# 10 Hz (600 samples) from the trim state V = 104.67 m/s, alpha = theta = 0.05 rad, q = 0; the
# elevator a 3-2-1-1 of 0.02 rad, time unit 0.35 s, from 1.0 s about its trim -0.02 rad; the
# thrust a 3-2-1-1 of 800 N (0.02 x the case's input scale 40000 N), time unit 0.45 s, from
# 1.7 s about its trim 8000 N; the inputs recorded exactly, the 7 outputs with the case's
# white noise (sigma 0.1 m/s, 0.001 rad, 0.001 rad, 0.001 rad/s, 0.005 rad/s^2, 0.05 m/s^2,
# 0.05 m/s^2). The noise sequence is flightid simulate's (--seed=2026), not the benchmark's
# generator's, so the estimates differ from the benchmark's by about their standard errors.
model: ../../../datasets/models/longitudinal_point_mass.yaml
duration: 59.9
sample_rate: 10
initial_state: {V: 104.67, alpha: 0.05, theta: 0.05, q: 0}
interpolation: linear
inputs:
  de: {signal: 3211, start: 1.0, time_unit: 0.35, amplitude: 0.02, offset: -0.02, unit: rad}
  FE: {signal: 3211, start: 1.7, time_unit: 0.45, amplitude: 800, offset: 8000, unit: N}
channels:
  de:    {column: de_rad, unit: rad}
  FE:    {column: FE_N, unit: N}
  V:     {column: V_mps, unit: m/s, noise: 0.1}
  alpha: {column: alpha_rad, unit: rad, noise: 0.001}
  theta: {column: theta_rad, unit: rad, noise: 0.001}
  q:     {column: q_radps, unit: rad/s, noise: 0.001}
  qdot:  {column: qdot_radps2, unit: rad/s^2, noise: 0.005}
  ax:    {column: ax_mps2, unit: m/s^2, noise: 0.05}
  az:    {column: az_mps2, unit: m/s^2, noise: 0.05}

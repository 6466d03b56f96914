# The relaxed-static-stability fighter of ../closed-loop-unstable (Ma = +3 1/s^2, open-loop root
# +0.7321 1/s) under its stabilizing control law, now with white process noise on the airframe's
# state equations (closed_loop_short_period_process_noise.yaml): F_w = 0.5 m/s^1.5 and
# F_q = 0.02 rad/s^1.5, the continuous-time intensities of the filter-error model. The noise
# inputs nw, nq get independent Gaussian samples of sigma F/sqrt(dt), held over each step (zoh):
# the u and v components of a Dryden field of scale length 0.15 m, whose correlation from one
# 0.02 s sample to the next, exp(-V dt/L) = exp(-20) = 2e-9, is nil (MakeDrydenFilter discretizes
# exactly). Pilot 3-2-1-1 on de_pilot (2 deg, 0.5 s), 20 s at 50 Hz, sensor noise 0.01 in each
# channel's unit. Regenerate with
#   flightid simulate --maneuver=datasets/flights/closed-loop-unstable-process-noise/maneuver.yaml --seed=2027 --log=datasets/flights/closed-loop-unstable-process-noise/log.csv
model: ../../models/closed_loop_short_period_process_noise.yaml
truth: ../../aircraft/rss-fighter/derivatives.csv
duration: 20
sample_rate: 50
interpolation: zoh
turbulence:
  airspeed: 150
  sigma_u: 3.5355339059327378
  sigma_v: 0.1414213562373095
  sigma_w: 0
  length: 0.15
  inputs: {u: nw, v: nq}
inputs:
  de_pilot: {signal: 3211, start: 1.0, time_unit: 0.5, amplitude: 2.0, unit: deg}
channels:
  de_pilot: {column: pilot_elevator_deg, unit: deg, noise: 0.01}
  de:       {column: elevator_deg, unit: deg, noise: 0.01}
  w:        {column: w_mps, unit: m/s, noise: 0.05}
  q:        {column: q_dps, unit: deg/s, noise: 0.05}

# The relaxed-static-stability fighter (datasets/aircraft/rss-fighter: Ma = +3 1/s^2, open-loop
# root +0.7321 1/s) flown under its stabilizing control law (closed_loop_short_period.yaml:
# alpha and pitch-rate feedback, 20.2 rad/s actuator; closed-loop poles -1.879 +- 1.710j and
# -18.44 1/s) through a pilot 3-2-1-1 on de_pilot: 2 deg, time unit 0.5 s (1.6/wn of the closed
# loop would be 0.63 s). The recorder is nearly noise-free (0.001 in each channel's unit) and
# samples at 200 Hz: in closed loop the elevator is almost a linear combination of the states,
# and the equation-error regression amplifies the error of the numerical state derivatives
# (O(dt^2)): at 50 Hz its unstable root is 3.2 % low and Zde 7 %
# (datasets/experiments/closed-loop-unstable/README.md). Regenerate with
#   flightid simulate --maneuver=datasets/flights/closed-loop-unstable/maneuver.yaml --seed=2026 --log=datasets/flights/closed-loop-unstable/log.csv
model: ../../models/closed_loop_short_period.yaml
truth: ../../aircraft/rss-fighter/derivatives.csv
duration: 15
sample_rate: 200
inputs:
  de_pilot: {signal: 3211, start: 1.0, time_unit: 0.5, amplitude: 2.0, unit: deg}
channels:
  de_pilot: {column: pilot_elevator_deg, unit: deg, noise: 0.001}
  de:       {column: elevator_deg, unit: deg, noise: 0.001}
  w:        {column: w_mps, unit: m/s, noise: 0.001}
  q:        {column: q_dps, unit: deg/s, noise: 0.001}

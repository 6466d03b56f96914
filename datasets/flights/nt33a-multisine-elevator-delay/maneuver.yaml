# The NT-33A elevator multisine of datasets/flights/nt33a-longitudinal-multisine recorded with an
# elevator channel that lags the surface by 60 ms (a position transducer behind a filter, or a
# recorder that stamps the sample late): recorded de(t) = de(t - 0.06 s). The experiment beside
# it estimates that delay as a time shift of the input (shift: estimate), which must come out as
# -0.06 s (the convention of flightid/identify/channel_shift.h: the recorded samples moved
# 0.06 s earlier). Regenerate with the command in log.truth.csv.
model: ../../models/nt33a_longitudinal_body.yaml
truth: ../../aircraft/nt33a/derivatives.csv
duration: 40
sample_rate: 25
inputs:
  de: {signal: multisine, start: 0, f0: 0.05, f1: 1.5, duration: 40, amplitude: 1.0, unit: deg}
channels:
  de:    {column: elevator_deg, unit: deg, noise: 0.005, delay: 0.06}
  u:     {column: u_mps, unit: m/s, noise: 0.1}
  alpha: {column: alpha_deg, unit: deg, noise: 0.05}
  q:     {column: q_dps, unit: deg/s, noise: 0.05}
  theta: {column: theta_deg, unit: deg, noise: 0.05}
  az:    {column: az_mps2, unit: m/s^2, noise: 0.05}

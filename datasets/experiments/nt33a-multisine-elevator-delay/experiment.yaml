# The NT-33A longitudinal model against an elevator multisine whose elevator channel lags by
# 60 ms (datasets/flights/nt33a-multisine-elevator-delay): the delay is estimated with the
# derivatives as a time shift of the input, de(t) = de_recorded(t - shift_de), interpolated by a
# Catmull-Rom spline in ceres::Jet so its sensitivity is exact (flightid/identify/channel_shift.h).
# Expected: shift_de = -0.06 s within its Cramer-Rao bound (tests/identify/channel_shift_test.cc).
model: ../../models/nt33a_longitudinal_body.yaml
time: time_s
data:
  - name: multisine
    file: ../../flights/nt33a-multisine-elevator-delay/log.csv
    initial_state: {u: 0, w: 0, q: 0, theta: 0}
channels:
  de:    {column: elevator_deg, unit: deg, shift: {start: 0, bounds: [-0.3, 0.3]}}
  u:     u_mps
  alpha: {column: alpha_deg, unit: deg}
  q:     {column: q_dps, unit: deg/s}
  theta: {column: theta_deg, unit: deg}
  az:    az_mps2
fit:
  method: output_error
  outputs: [u, alpha, q, theta, az]

# Filter-error fit of the NT-33A linear longitudinal derivatives to a flight in moderate Dryden
# turbulence (datasets/flights/nt33a-longitudinal-turbulence; the gusts were not recorded). The
# model carries the gusts as states of their Dryden forming filters
# (datasets/models/nt33a_longitudinal_dryden.yaml), driven by the process noise that filter
# error estimates with the 10 derivatives: F_ug and F_wg1 (truth 2.0384 and 1.8195 m/s^1.5).
# The aircraft is trimmed before the maneuver, so the perturbation states start at zero; the
# gust states start at their estimates. Output error on the same data
# (tests/identify/filter_error_test.cc) takes the turbulence for measurement noise.
model: ../../models/nt33a_longitudinal_dryden.yaml
time: time_s
data:
  - name: 3211
    file: ../../flights/nt33a-longitudinal-turbulence/log.csv
    initial_state: {u: 0, w: 0, q: 0, theta: 0}
channels:
  de:    {column: elevator_deg, unit: deg}
  u:     u_mps
  alpha: {column: alpha_deg, unit: deg}
  q:     {column: q_dps, unit: deg/s}
  theta: {column: theta_deg, unit: deg}
  az:    az_mps2
fit:
  method: filter_error
  outputs: [u, alpha, q, theta, az]
  initial_state: estimate
  process_noise: [ug, wg1]

# ATTAS elevator 3-2-1-1 maneuvers, short-period output-error fit (Jategaonkar 2015, flight-data
# supplement fAttasElv1/2). The data live in ../shared/flight-data (not in users' clones);
# tests/identify/attas_test.cc skips when they are absent.
# As for the book's reference numbers, both maneuvers start from the first sample of maneuver 1
# (see the README of the data set); the initial states are fixed.
model: ../../models/short_period_bias.yaml
time: time_s
data:
  - name: elv1
    file: ../../../../shared/flight-data/attas-short-period/attas_elv1.csv
    initial_state: {alpha: 0.038877854859996924, q: -0.0027082274003196014}
  - name: elv2
    file: ../../../../shared/flight-data/attas-short-period/attas_elv2.csv
    initial_state: {alpha: 0.038877854859996924, q: -0.0027082274003196014}
channels:
  alpha: alpha_rad
  q: q_radps
  de: elevator_rad
fit:
  method: output_error
  outputs: [alpha, q]
  noise: estimate
  interpolation: linear
  convergence: 1e-8

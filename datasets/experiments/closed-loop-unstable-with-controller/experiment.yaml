# The closed-loop-unstable data fitted with the flight control law in the model
# (closed_loop_short_period.yaml: de_command = Kw w + Kq q + de_pilot, the actuator, the gains
# fixed at their known values) and the pilot input as the measured input, from the same
# handbook start values as ../closed-loop-unstable (README.md there). The recorded elevator is
# the actuator state, fitted as an output; its first sample is the initial state.
model: ../../models/closed_loop_short_period.yaml
time: time_s
data:
  - name: 3211
    file: ../../flights/closed-loop-unstable/log.csv
    initial_state: {w: 0, q: 0, de: 0}
channels:
  de_pilot: {column: pilot_elevator_deg, unit: deg}
  de:       {column: elevator_deg, unit: deg}
  w:        w_mps
  q:        {column: q_dps, unit: deg/s}
fit:
  method: output_error
  outputs: [w, q, de]

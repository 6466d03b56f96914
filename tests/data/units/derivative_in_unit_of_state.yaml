# Planted fault: h_dot has the unit of h, not of h per second (the time constant is missing).
name: derivative_in_unit_of_state
states: {h: m}
constants:
  h_ref: {value: 1000, unit: m}
equations:
  - h_dot = h_ref - h
outputs:
  h: m

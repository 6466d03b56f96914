# Planted fault: an exponent with a unit.
name: exponent_with_unit
states: {h: m}
constants:
  c: {value: 2, unit: m/s}
  n: {value: 2, unit: m}
equations:
  - h_dot = c*2^n
outputs:
  h: m

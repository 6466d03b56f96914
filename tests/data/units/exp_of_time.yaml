# Planted fault: exp of a quantity with a unit (the time constant tau is missing).
name: exp_of_time
states: {x: m}
inputs: {t: s}
constants:
  k: {value: 1, unit: m/s}
equations:
  - x_dot = k*exp(-t)
outputs:
  x: m

# Planted fault: a speed to the power 1.5.
name: fractional_power
states: {V: m/s}
parameters:
  c: {value: -0.01, unit: 1/m}
equations:
  - V_dot = c*V^1.5
outputs:
  V: m/s

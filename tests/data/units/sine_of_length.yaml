# Planted fault: the sine of a length (h where the flight-path angle gamma was meant).
name: sine_of_length
states: {h: m, gamma: rad}
inputs: {q: rad/s}
constants:
  V: {value: 100, unit: m/s}
equations:
  - h_dot = V*sin(h)
  - gamma_dot = q
outputs:
  h: m

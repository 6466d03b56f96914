# Planted fault: the square root of a height (sqrt(2*g*h) was meant).
name: sqrt_of_length
states: {h: m}
constants:
  g: {value: 9.80665, unit: m/s^2}
equations:
  - h_dot = -sqrt(h)
outputs:
  h: m

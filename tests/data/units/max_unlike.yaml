# Planted fault: max of a speed and a height.
name: max_unlike
states: {V: m/s, h: m}
constants:
  k: {value: 1, unit: 1/s}
equations:
  - V_dot = -k*V
  - h_dot = max(V, h)
outputs:
  h: m

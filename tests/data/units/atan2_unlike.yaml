# Planted fault: atan2 of a velocity and a rate.
name: atan2_unlike
states: {w: m/s, q: rad/s}
constants:
  k: {value: 1, unit: 1/s}
equations:
  - w_dot = -k*w
  - q_dot = -k*q
outputs:
  alpha: {unit: rad, equation: "atan2(w, q)"}

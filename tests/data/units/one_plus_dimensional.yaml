# Planted fault: 1 + Zq with Zq in m/s (the literal 1 is dimensionless, so Zq must be too).
name: one_plus_dimensional
states: {alpha: rad, q: rad/s}
parameters:
  Za: {value: -0.2, unit: 1/s}
  Zq: {value: 0.02, unit: m/s}
  Mq: {value: -1, unit: 1/s}
equations:
  - alpha_dot = Za*alpha + (1 + Zq)*q
  - q_dot = Mq*q
outputs:
  alpha: rad

# Planted fault: the output az is declared in m/s; its equation gives an acceleration.
name: output_unit
states: {alpha: rad, q: rad/s}
inputs: {de: rad}
parameters:
  Za:  {value: -150, unit: m/s^2}
  Ma:  {value: -3, unit: 1/s^2}
  Mq:  {value: -1, unit: 1/s}
  Mde: {value: -4, unit: 1/s^2}
constants:
  V: {value: 100, unit: m/s}
equations:
  - alpha_dot = Za/V*alpha + q
  - q_dot = Ma*alpha + Mq*q + Mde*de
outputs:
  alpha: rad
  az: {unit: m/s, equation: Za*alpha}

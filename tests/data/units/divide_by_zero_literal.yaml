# Planted fault: a division by the number 0.
name: divide_by_zero_literal
states: {q: rad/s}
parameters:
  Mq: {value: -1, unit: 1/s}
equations:
  - q_dot = Mq*q/0
outputs:
  q: rad/s

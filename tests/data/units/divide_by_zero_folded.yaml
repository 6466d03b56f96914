# Planted fault: a denominator that folds to the constant 0 (k = 1).
name: divide_by_zero_folded
states: {q: rad/s}
parameters:
  Mq: {value: -1, unit: 1/s}
constants:
  k: {value: 1, unit: "-"}
definitions:
  - G = 1 - k
equations:
  - q_dot = Mq*q/G
outputs:
  q: rad/s

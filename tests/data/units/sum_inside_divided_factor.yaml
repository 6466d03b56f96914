# Planted fault: Yp declared in kg inside a sum divided by V (the side-force equation).
name: sum_inside_divided_factor
states: {beta: rad, p: rad/s}
inputs: {da: rad}
parameters:
  Yb:  {value: -15, unit: m/s^2}
  Yp:  {value: 0.1, unit: kg}
  Lp:  {value: -1, unit: 1/s}
  Lda: {value: 4, unit: 1/s^2}
constants:
  V: {value: 100, unit: m/s}
equations:
  - beta_dot = (Yb*beta + Yp*p)/V
  - p_dot = Lp*p + Lda*da
outputs:
  beta: rad

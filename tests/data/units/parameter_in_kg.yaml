# Planted fault: Lp declared in kg; the roll equation needs 1/s (Lp*p in rad/s^2).
name: parameter_in_kg
states: {p: rad/s}
inputs: {da: rad}
parameters:
  Lp:  {value: -1.5, unit: kg}
  Lda: {value: 4.5, unit: 1/s^2}
equations:
  - p_dot = Lda*da + Lp*p
outputs:
  p: rad/s

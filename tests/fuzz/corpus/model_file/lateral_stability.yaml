# Linear lateral-directional model in stability axes with unprimed derivatives and the product
# of inertia, states [beta, p, phi, r] (lib/flightid/models/linear_models.h):
#   V beta' = Yb beta + Yp p + g cos(th0) phi + (Yr - V) r + Yda da + Ydr dr
#   p' - (Ixz/Ix) r' = Lb beta + Lp p + Lr r + Lda da + Ldr dr
#   r' - (Ixz/Iz) p' = Nb beta + Np p + Nr r + Nda da + Ndr dr,     phi' = p
# solved for p' and r' with G = 1 / (1 - Ixz^2 / (Ix Iz)). Inertias: Airbus A300 (issue #2).
name: lateral_stability
description: Linear lateral-directional model, stability axes, unprimed derivatives with Ixz
states: {beta: rad, p: rad/s, phi: rad, r: rad/s}
inputs: {da: rad, dr: rad}
parameters:
  Yb:  {value: -15.0, unit: m/s^2}
  Yp:  {value: 0.0, unit: m/s}
  Yr:  {value: 0.0, unit: m/s}
  Lb:  {value: -1.2, unit: 1/s^2}
  Lp:  {value: -1.1, unit: 1/s}
  Lr:  {value: 0.35, unit: 1/s}
  Nb:  {value: 0.6, unit: 1/s^2}
  Np:  {value: -0.07, unit: 1/s}
  Nr:  {value: -0.25, unit: 1/s}
  Yda: {value: 0.0, unit: m/s^2}
  Ydr: {value: 2.5, unit: m/s^2}
  Lda: {value: 0.4, unit: 1/s^2}
  Ldr: {value: 0.05, unit: 1/s^2}
  Nda: {value: 0.02, unit: 1/s^2}
  Ndr: {value: -0.4, unit: 1/s^2}
constants:
  V:      {value: 130, unit: m/s}
  gamma0: {value: 0, unit: deg}
  g:      {value: 9.80665, unit: m/s^2}
  Ix:     {value: 5.55e6, unit: kg*m^2}
  Iz:     {value: 14.51e6, unit: kg*m^2}
  Ixz:    {value: 3.3e4, unit: kg*m^2}
definitions:
  - G = 1/(1 - Ixz^2/(Ix*Iz))
  - L_sum = Lb*beta + Lp*p + Lr*r + Lda*da + Ldr*dr
  - N_sum = Nb*beta + Np*p + Nr*r + Nda*da + Ndr*dr
equations:
  - beta_dot = (Yb*beta + Yp*p + g*cos(gamma0)*phi + (Yr - V)*r + Yda*da + Ydr*dr)/V
  - p_dot = G*(L_sum + Ixz/Ix*N_sum)
  - phi_dot = p
  - r_dot = G*(N_sum + Ixz/Iz*L_sum)
outputs:
  beta: rad
  p: rad/s
  phi: rad
  r: rad/s
  ay: {unit: m/s^2, equation: V*beta_dot - g*cos(gamma0)*phi + V*r}

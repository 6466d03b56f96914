# Linear lateral-directional model in body axes with primed (Ixz-eliminated) derivatives,
# states [beta, p, r, phi] (NASA CR-2144 form; datasets/reference/cr2144/README.md):
#   beta' = Yv beta + sin(a0) p - cos(a0) r + (g cos(th0) / V) phi + Yda* da + Ydr* dr
#   p' = L'b beta + L'p p + L'r r + L'da da + L'dr dr,   r' likewise with N',   phi' = p + tan(th0) r
# ay = Y/m = V beta' - g cos(th0) phi + U0 r - W0 p. Start values about 30 % from the NT-33A's.
name: nt33a_lateral_body_primed
description: NT-33A linear lateral-directional model, body axes, primed derivatives
states:
  beta: rad
  p: rad/s
  r: rad/s
  phi: rad
inputs:
  da: rad
  dr: rad
parameters:
  Yv:        {value: -0.09, unit: 1/s}
  Lb_prime:  {value: -4.0, unit: 1/s^2}
  Lp_prime:  {value: -1.5, unit: 1/s}
  Lr_prime:  {value: 0.45, unit: 1/s}
  Nb_prime:  {value: 0.9, unit: 1/s^2}
  Np_prime:  {value: -0.08, unit: 1/s}
  Nr_prime:  {value: -0.28, unit: 1/s}
  Lda_prime: {value: 4.5, unit: 1/s^2}
  Ldr_prime: {value: 0.0, unit: 1/s^2}
  Nda_prime: {value: 0.0, unit: 1/s^2}
  Ndr_prime: {value: -0.9, unit: 1/s^2}
  Ydr_star:  {value: 0.02, unit: 1/s}
  Yda_star:  {value: 0, unit: 1/s, free: false}
constants:
  V:      {value: 228.0, unit: ft/s}
  alpha0: {value: 2.20, unit: deg}
  gamma0: {value: 0, unit: deg}
  g:      {value: 9.80665, unit: m/s^2}
definitions:
  - theta0 = alpha0 + gamma0
equations:
  - beta_dot = Yv*beta + sin(alpha0)*p - cos(alpha0)*r + g*cos(theta0)/V*phi + Yda_star*da + Ydr_star*dr
  - p_dot = Lb_prime*beta + Lp_prime*p + Lr_prime*r + Lda_prime*da + Ldr_prime*dr
  - r_dot = Nb_prime*beta + Np_prime*p + Nr_prime*r + Nda_prime*da + Ndr_prime*dr
  - phi_dot = p + tan(theta0)*r
outputs:
  beta: rad
  p: rad/s
  r: rad/s
  phi: rad
  ay: {unit: m/s^2, equation: V*beta_dot - g*cos(theta0)*phi + V*cos(alpha0)*r - V*sin(alpha0)*p}

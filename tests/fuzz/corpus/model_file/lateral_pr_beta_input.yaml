# Roll and yaw rate model with sideslip as a measured input (Klein & Morelli 2006, sec. 6.5): the
# lateral moment equations alone, states [p, r], inputs [beta, da, dr], primed derivatives, so
# roll and yaw damping are identified without the side-force equation and its kinematics.
name: lateral_pr_beta_input
description: Lateral p-r model with beta as a measured input (primed derivatives, biases)
states: {p: rad/s, r: rad/s}
inputs: {beta: rad, da: rad, dr: rad}
parameters:
  L0:        {value: 0.0, unit: rad/s^2}
  Lb_prime:  {value: -4.0, unit: 1/s^2}
  Lp_prime:  {value: -1.5, unit: 1/s}
  Lr_prime:  {value: 0.45, unit: 1/s}
  Lda_prime: {value: 4.5, unit: 1/s^2}
  Ldr_prime: {value: 0.0, unit: 1/s^2}
  N0:        {value: 0.0, unit: rad/s^2}
  Nb_prime:  {value: 0.9, unit: 1/s^2}
  Np_prime:  {value: -0.08, unit: 1/s}
  Nr_prime:  {value: -0.28, unit: 1/s}
  Nda_prime: {value: 0.0, unit: 1/s^2}
  Ndr_prime: {value: -0.9, unit: 1/s^2}
equations:
  - p_dot = L0 + Lb_prime*beta + Lp_prime*p + Lr_prime*r + Lda_prime*da + Ldr_prime*dr
  - r_dot = N0 + Nb_prime*beta + Np_prime*p + Nr_prime*r + Nda_prime*da + Ndr_prime*dr
outputs:
  p: rad/s
  r: rad/s
  pdot: {unit: rad/s^2, equation: p_dot}
  rdot: {unit: rad/s^2, equation: r_dot}

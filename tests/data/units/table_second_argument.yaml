# Planted fault: the second argument of a 2-D table (elevator, in deg) is a pitch rate.
name: table_second_argument
states: {alpha: rad, q: rad/s}
inputs: {de: rad}
constants:
  k: {value: 2, unit: 1/s^2}
tables:
  Cm_table: {breakpoints: [[-4, 0, 8], [-10, 10]], breakpoint_unit: [deg, deg],
             values: [[0.1, -0.2], [0.05, -0.25], [-0.1, -0.4]]}
equations:
  - alpha_dot = q
  - q_dot = k*Cm_table(alpha, q)
outputs:
  q: rad/s

# Planted fault: a table of values in m/s stands for a dimensionless coefficient.
name: table_values
states: {alpha: rad, q: rad/s}
constants:
  k: {value: 2, unit: 1/s}
tables:
  CZ_table: {breakpoints: [-0.1, 0.0, 0.2], values: [-0.5, 0.0, 1.0], unit: m/s}
equations:
  - alpha_dot = q - k*CZ_table(alpha)
  - q_dot = -k*q
outputs:
  q: rad/s

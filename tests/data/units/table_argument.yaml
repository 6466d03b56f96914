# Planted fault: a table with breakpoints in deg is called with the airspeed.
name: table_argument
states: {V: m/s, alpha: rad}
inputs: {q: rad/s}
constants:
  g: {value: 9.80665, unit: m/s^2}
tables:
  CL_table: {breakpoints: [-4, 0, 8, 16], breakpoint_unit: deg, values: [-0.2, 0.1, 0.7, 1.1]}
definitions:
  - CL = CL_table(V)
equations:
  - V_dot = -g*CL
  - alpha_dot = q
outputs:
  V: m/s

# Planted fault: a definition adds a speed and an angle.
name: velocity_plus_angle
states: {V: m/s, alpha: rad}
inputs: {ax: m/s^2, q: rad/s}
definitions:
  - V_alpha = V + alpha
equations:
  - V_dot = ax
  - alpha_dot = q
outputs:
  V_alpha: {unit: m/s, equation: V_alpha}

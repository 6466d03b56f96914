# Flight-path reconstruction in the vertical plane: flight_path_reconstruction.yaml with the
# wings level (phi = p = r = 0, v = 0), for records of longitudinal maneuvers that carry no lateral
# channels (the ATTAS elevator maneuvers of Jategaonkar 2015, for one). States u w theta h; inputs
# the accelerometers ax az (specific force at the c.g., m/s^2) and the pitch-rate gyro q:
#   u' = ax - q w - g sin(theta),   w' = az + q u + g cos(theta),   theta' = q,
#   h' = u sin(theta) - w cos(theta)
# with x_true = (x_measured - x_bias) / (1 + x_scale) for each IMU channel. The horizontal wind
# along the flight path wind_x and the vertical wind wind_down (m/s, fixed at 0) enter the
# air-relative velocity (u - cos(theta) wind_x + sin(theta) wind_down, w - sin(theta) wind_x -
# cos(theta) wind_down); the alpha vane at (x_alpha, z_alpha) from the c.g. reads
# atan2(w_a - q x_alpha, u_a + q z_alpha). Sensor parameters <output>_bias and <output>_scale,
# outputs <name>_true without sensor errors, as in flight_path_reconstruction.yaml. Free by
# default: the three IMU biases and the alpha vane's bias and scale factor.
name: flight_path_reconstruction_longitudinal
description: Longitudinal kinematic model for flight-path reconstruction, IMU as inputs, air-data, attitude and altitude sensor errors
states:
  u: m/s
  w: m/s
  theta: rad
  h: m
inputs:
  ax: m/s^2
  az: m/s^2
  q: rad/s
parameters:
  ax_bias: {value: 0, unit: m/s^2}
  az_bias: {value: 0, unit: m/s^2}
  q_bias: {value: 0, unit: rad/s}
  ax_scale: {value: 0, unit: "-", free: false}
  az_scale: {value: 0, unit: "-", free: false}
  q_scale: {value: 0, unit: "-", free: false}
  V_bias: {value: 0, unit: m/s, free: false}
  V_scale: {value: 0, unit: "-", free: false}
  alpha_bias: {value: 0, unit: rad}
  alpha_scale: {value: 0, unit: "-"}
  theta_bias: {value: 0, unit: rad, free: false}
  h_bias: {value: 0, unit: m, free: false}
  wind_x: {value: 0, unit: m/s, free: false}
  wind_down: {value: 0, unit: m/s, free: false}
  x_alpha: {value: 0, unit: m, free: false}
  z_alpha: {value: 0, unit: m, free: false}
constants:
  g: {value: 9.80665, unit: m/s^2}
definitions:
  - axt = (ax - ax_bias)/(1 + ax_scale)
  - azt = (az - az_bias)/(1 + az_scale)
  - qt = (q - q_bias)/(1 + q_scale)
  - ua = u - cos(theta)*wind_x + sin(theta)*wind_down
  - wa = w - sin(theta)*wind_x - cos(theta)*wind_down
  - Vt = sqrt(ua^2 + wa^2)
equations:
  - u_dot = axt - qt*w - g*sin(theta)
  - w_dot = azt + qt*u + g*cos(theta)
  - theta_dot = qt
  - h_dot = u*sin(theta) - w*cos(theta)
outputs:
  V: {unit: m/s, equation: (1 + V_scale)*Vt + V_bias}
  alpha: {unit: rad, equation: "(1 + alpha_scale)*atan2(wa - qt*x_alpha, ua + qt*z_alpha) + alpha_bias"}
  theta: {unit: rad, equation: theta + theta_bias}
  h: {unit: m, equation: h + h_bias}
  V_true: {unit: m/s, equation: Vt}
  alpha_true: {unit: rad, equation: "atan2(wa, ua)"}
  theta_true: {unit: rad, equation: theta}
  h_true: {unit: m, equation: h}
  ax_true: {unit: m/s^2, equation: axt}
  az_true: {unit: m/s^2, equation: azt}
  q_true: {unit: rad/s, equation: qt}

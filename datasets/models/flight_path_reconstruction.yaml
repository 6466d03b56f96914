# Flight-path reconstruction (the data-compatibility check) in six degrees of freedom: the
# kinematics of a rigid body over a flat, non-rotating Earth driven by the measured IMU, with the
# air data, attitude and altitude as outputs, each with the errors of its sensor (Jategaonkar 2015,
# ch. 10; Klein & Morelli 2006, ch. 10 and eq. 10.19; Mulder et al. 1999 for the error model).
#
# States: the inertial velocity in body axes u v w (FRD), the 3-2-1 Euler angles phi theta psi and
# the altitude h (up). Inputs: the accelerometers ax ay az (specific force at the c.g., body axes,
# m/s^2; -g in az in level flight) and the rate gyros p q r (rad/s). The IMU's errors are taken
# out first: x_true = (x_measured - x_bias) / (1 + x_scale), so that a sensor reading
# (1 + scale) x + bias (the convention of `flightid simulate`) gives back x. Then
#   u' = ax + r v - q w - g sin(theta)
#   v' = ay + p w - r u + g cos(theta) sin(phi)
#   w' = az + q u - p v + g cos(theta) cos(phi)
#   phi' = p + (q sin(phi) + r cos(phi)) tan(theta),  theta' = q cos(phi) - r sin(phi),
#   psi' = (q sin(phi) + r cos(phi)) / cos(theta)
#   h' = u sin(theta) - v sin(phi) cos(theta) - w cos(phi) cos(theta)
# The wind is constant in NED axes (wind_north, wind_east, wind_down: the air moves with that
# velocity; fixed at 0 here); the air-relative velocity is (u, v, w) - body_from_ned (wind).
# Without a measurement of the inertial velocity a constant horizontal wind is not observable:
# the inertial velocity obeys V' = f + g - omega x V and the body components of a constant NED
# wind W' = -omega x W, so the air-relative velocity V - W obeys the same equation whatever the
# wind, which only trades against the initial state; the altitude sees the vertical wind. The
# outputs v_north, v_east, v_down, the inertial velocity in NED axes (ned_from_body (u, v, w),
# what a GPS receiver measures; Jategaonkar 2015, ch. 10), make it observable: fit them and free
# wind_north, wind_east (and wind_down) with parameters: in the experiment (datasets/experiments/
# fpr-six-dof-wind). The vanes sit on a boom at (x, y, z) from the c.g. (body axes, m: x
# forward): the flow there is the air-relative velocity plus omega x r = (q z - r y,
# r x - p z, p y - q x), so the alpha vane reads atan2(w + p y - q x, u + q z - r y) and the beta
# vane asin(v + r x - p z over the local speed), each as (1 + scale) angle + bias. Airspeed is
# that of the c.g. Every sensor's parameters are named <output>_bias and <output>_scale; the
# outputs <name>_true are the same quantities at the c.g. without sensor errors (and, for the
# IMU, the corrected inputs): `flightid reconstruct` corrects a recorded channel by subtracting
# the model's sensor error <name> - <name>_true (flightid/pipeline/reconstruct_pipeline.h).
#
# Free by default: the six IMU biases and the alpha and beta vane biases and scale factors. The
# IMU and airspeed scale factors, the attitude and altitude biases, the wind and the boom
# position are fixed (parameters: in the experiment changes them). Time delays are the channel
# map's (shift: estimate). The initial states are estimated per segment (fit: initial_state:
# estimate); map u v w to expressions of the air data so that they start near the flight
# (u: {expression: "V*cos(alpha)*cos(beta)"} ...).
name: flight_path_reconstruction
description: Kinematic model for flight-path reconstruction, IMU as inputs, air-data, attitude and altitude sensor errors
states:
  u: m/s
  v: m/s
  w: m/s
  phi: rad
  theta: rad
  psi: rad
  h: m
inputs:
  ax: m/s^2
  ay: m/s^2
  az: m/s^2
  p: rad/s
  q: rad/s
  r: rad/s
parameters:
  ax_bias: {value: 0, unit: m/s^2}
  ay_bias: {value: 0, unit: m/s^2}
  az_bias: {value: 0, unit: m/s^2}
  p_bias: {value: 0, unit: rad/s}
  q_bias: {value: 0, unit: rad/s}
  r_bias: {value: 0, unit: rad/s}
  ax_scale: {value: 0, unit: "-", free: false}
  ay_scale: {value: 0, unit: "-", free: false}
  az_scale: {value: 0, unit: "-", free: false}
  p_scale: {value: 0, unit: "-", free: false}
  q_scale: {value: 0, unit: "-", free: false}
  r_scale: {value: 0, unit: "-", free: false}
  V_bias: {value: 0, unit: m/s, free: false}
  V_scale: {value: 0, unit: "-", free: false}
  alpha_bias: {value: 0, unit: rad}
  alpha_scale: {value: 0, unit: "-"}
  beta_bias: {value: 0, unit: rad}
  beta_scale: {value: 0, unit: "-"}
  phi_bias: {value: 0, unit: rad, free: false}
  theta_bias: {value: 0, unit: rad, free: false}
  psi_bias: {value: 0, unit: rad, free: false}
  h_bias: {value: 0, unit: m, free: false}
  wind_north: {value: 0, unit: m/s, free: false}
  wind_east: {value: 0, unit: m/s, free: false}
  wind_down: {value: 0, unit: m/s, free: false}
  x_alpha: {value: 0, unit: m, free: false}
  y_alpha: {value: 0, unit: m, free: false}
  z_alpha: {value: 0, unit: m, free: false}
  x_beta: {value: 0, unit: m, free: false}
  y_beta: {value: 0, unit: m, free: false}
  z_beta: {value: 0, unit: m, free: false}
constants:
  g: {value: 9.80665, unit: m/s^2}
definitions:
  - axt = (ax - ax_bias)/(1 + ax_scale)
  - ayt = (ay - ay_bias)/(1 + ay_scale)
  - azt = (az - az_bias)/(1 + az_scale)
  - pt = (p - p_bias)/(1 + p_scale)
  - qt = (q - q_bias)/(1 + q_scale)
  - rt = (r - r_bias)/(1 + r_scale)
  - uw = cos(theta)*cos(psi)*wind_north + cos(theta)*sin(psi)*wind_east - sin(theta)*wind_down
  - vw = (sin(phi)*sin(theta)*cos(psi) - cos(phi)*sin(psi))*wind_north + (sin(phi)*sin(theta)*sin(psi) + cos(phi)*cos(psi))*wind_east + sin(phi)*cos(theta)*wind_down
  - ww = (cos(phi)*sin(theta)*cos(psi) + sin(phi)*sin(psi))*wind_north + (cos(phi)*sin(theta)*sin(psi) - sin(phi)*cos(psi))*wind_east + cos(phi)*cos(theta)*wind_down
  - ua = u - uw
  - va = v - vw
  - wa = w - ww
  - Vt = sqrt(ua^2 + va^2 + wa^2)
  - ual = ua + qt*z_alpha - rt*y_alpha
  - wal = wa + pt*y_alpha - qt*x_alpha
  - ubl = ua + qt*z_beta - rt*y_beta
  - vbl = va + rt*x_beta - pt*z_beta
  - wbl = wa + pt*y_beta - qt*x_beta
  - vn = cos(theta)*cos(psi)*u + (sin(phi)*sin(theta)*cos(psi) - cos(phi)*sin(psi))*v + (cos(phi)*sin(theta)*cos(psi) + sin(phi)*sin(psi))*w
  - ve = cos(theta)*sin(psi)*u + (sin(phi)*sin(theta)*sin(psi) + cos(phi)*cos(psi))*v + (cos(phi)*sin(theta)*sin(psi) - sin(phi)*cos(psi))*w
  - vd = -sin(theta)*u + sin(phi)*cos(theta)*v + cos(phi)*cos(theta)*w
equations:
  - u_dot = axt + rt*v - qt*w - g*sin(theta)
  - v_dot = ayt + pt*w - rt*u + g*cos(theta)*sin(phi)
  - w_dot = azt + qt*u - pt*v + g*cos(theta)*cos(phi)
  - phi_dot = pt + (qt*sin(phi) + rt*cos(phi))*tan(theta)
  - theta_dot = qt*cos(phi) - rt*sin(phi)
  - psi_dot = (qt*sin(phi) + rt*cos(phi))/cos(theta)
  - h_dot = u*sin(theta) - v*sin(phi)*cos(theta) - w*cos(phi)*cos(theta)
outputs:
  V: {unit: m/s, equation: (1 + V_scale)*Vt + V_bias}
  alpha: {unit: rad, equation: "(1 + alpha_scale)*atan2(wal, ual) + alpha_bias"}
  beta: {unit: rad, equation: "(1 + beta_scale)*asin(vbl/sqrt(ubl^2 + vbl^2 + wbl^2)) + beta_bias"}
  phi: {unit: rad, equation: phi + phi_bias}
  theta: {unit: rad, equation: theta + theta_bias}
  psi: {unit: rad, equation: psi + psi_bias}
  h: {unit: m, equation: h + h_bias}
  v_north: {unit: m/s, equation: vn}
  v_east: {unit: m/s, equation: ve}
  v_down: {unit: m/s, equation: vd}
  V_true: {unit: m/s, equation: Vt}
  alpha_true: {unit: rad, equation: "atan2(wa, ua)"}
  beta_true: {unit: rad, equation: asin(va/Vt)}
  phi_true: {unit: rad, equation: phi}
  theta_true: {unit: rad, equation: theta}
  psi_true: {unit: rad, equation: psi}
  h_true: {unit: m, equation: h}
  ax_true: {unit: m/s^2, equation: axt}
  ay_true: {unit: m/s^2, equation: ayt}
  az_true: {unit: m/s^2, equation: azt}
  p_true: {unit: rad/s, equation: pt}
  q_true: {unit: rad/s, equation: qt}
  r_true: {unit: rad/s, equation: rt}

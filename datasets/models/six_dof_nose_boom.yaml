# The nonlinear 6-DOF model of six_dof.yaml with air-data vanes on a nose boom: the angles of
# attack and sideslip that vanes at (x_boom, y_boom, z_boom) from the c.g. (body axes, m; x
# forward, z down) read, where the flow is the air-relative velocity plus omega x r = (q z - r y,
# r x - p z, p y - q x) (Klein & Morelli 2006, sec. 10.2; Jategaonkar 2015, ch. 10):
#   alpha_boom = atan2(wa + p y - q x, ua + q z - r y)
#   beta_boom  = asin((va + r x - p z) / |local flow|)
# The flights of datasets/flights/fpr-six-dof are flown with it, so that flight-path
# reconstruction (flight_path_reconstruction.yaml, whose vanes are modelled the same way) has
# position errors to correct. v_north, v_east and v_down are the inertial velocity in NED axes,
# what a GPS receiver measures (six_dof.yaml's north_dot, east_dot and -h_dot).
name: six_dof_nose_boom
description: Nonlinear 6-DOF model with Euler angles and alpha/beta vanes on a nose boom
include: six_dof.yaml
constants:
  x_boom: {value: 6.5, unit: m}
  y_boom: {value: 0.0, unit: m}
  z_boom: {value: 0.3, unit: m}
definitions:
  - ub = ua + q*z_boom - r*y_boom
  - vb = va + r*x_boom - p*z_boom
  - wb = wa + p*y_boom - q*x_boom
outputs:
  alpha_boom: {unit: rad, equation: "atan2(wb, ub)"}
  beta_boom: {unit: rad, equation: "asin(vb/sqrt(ub^2 + vb^2 + wb^2))"}
  v_north: {unit: m/s, equation: north_dot}
  v_east: {unit: m/s, equation: east_dot}
  v_down: {unit: m/s, equation: -h_dot}

# The gust velocities and rates of the 6-DOF models (six_dof_body.yaml) as inputs, in body axes:
# zero in still air; `flightid simulate` fills them with Dryden turbulence from `turbulence:` in a
# maneuver file (flightid/simulate/turbulence.h). Not a model by itself.
inputs:
  ug: m/s
  vg: m/s
  wg: m/s
  pg: rad/s
  qg: rad/s
  rg: rad/s

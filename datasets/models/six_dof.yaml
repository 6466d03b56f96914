# Nonlinear six-degree-of-freedom rigid-body model with Euler angles: the body-axis dynamics and
# aerodynamics of six_dof_body.yaml with the Euler angles and NED position of six_dof_euler.yaml
# (states u v w p q r phi theta psi north east h), inputs de da dr FE dT and the gusts ug vg wg
# pg qg rg as inputs (six_dof_gust_inputs.yaml) (Stevens, Lewis & Johnson 2016, eqs. 1.7-18 to
# 1.7-25; Etkin & Reid 1996, ch. 4). The parameters trim the aircraft in wings-level flight at
# V = 104.67 m/s, alpha = theta = 0.05 rad, de = -0.02 rad, FE = 8000 N
# (tests/models/six_dof_test.cc).
name: six_dof
description: Nonlinear 6-DOF rigid-body model with Ixz and Euler angles, coefficients CD CL Cm CY Cl Cn
include: [six_dof_euler.yaml, six_dof_gust_inputs.yaml]

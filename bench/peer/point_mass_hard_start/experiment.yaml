# Output-error fit of the peer comparison's third case (maneuver.yaml beside this file): the
# nonlinear longitudinal point-mass model, its 11 coefficients free, 7 outputs, 600 samples at
# 10 Hz, from the hard start of issue #20: start = factor x truth with the factors
#   CD0 0.05, CDV -0.15, CDa 2.9, CL0 1.55, CLV 0.72, CLa 1.67,
#   Cm0 0.37, CmV -1.36, Cma 0.5, Cmq 0.955, Cmde 0.69
# (CDa, CLa, Cma, Cmde are the issue's CD-alpha, CL-alpha, Cm-alpha, Cm-delta-e), the truth being
# the model file's values. The measurement-noise covariance R is estimated (relaxed). compare.py
# first writes log.csv here (git ignores it) with
# `flightid simulate --maneuver=maneuver.yaml --log=log.csv --seed=2026`.
model: ../../../datasets/models/longitudinal_point_mass.yaml
time: time_s
data:
  - name: 3211
    file: log.csv
    initial_state: {V: 104.67, alpha: 0.05, theta: 0.05, q: 0}
channels:
  de:    {column: de_rad, unit: rad}
  FE:    {column: FE_N, unit: N}
  V:     {column: V_mps, unit: m/s}
  alpha: {column: alpha_rad, unit: rad}
  theta: {column: theta_rad, unit: rad}
  q:     {column: q_radps, unit: rad/s}
  qdot:  {column: qdot_radps2, unit: rad/s^2}
  ax:    {column: ax_mps2, unit: m/s^2}
  az:    {column: az_mps2, unit: m/s^2}
parameters:
  CD0:  0.001158585   # 0.05 x 0.0231717
  CDV:  -0.003        # -0.15 x 0.02
  CDa:  0.87          # 2.9 x 0.3 (1/rad)
  CL0:  0.31720285    # 1.55 x 0.204647
  CLV:  0.072         # 0.72 x 0.1
  CLa:  7.515         # 1.67 x 4.5 (1/rad)
  Cm0:  0.00333       # 0.37 x 0.009
  CmV:  -0.0136       # -1.36 x 0.01
  Cma:  -0.45         # 0.5 x -0.9 (1/rad)
  Cmq:  -14.325       # 0.955 x -15
  Cmde: -0.897        # 0.69 x -1.3 (1/rad)
fit:
  method: output_error
  outputs: [V, alpha, theta, q, qdot, ax, az]
  noise: estimate

# Flight-path reconstruction (data-compatibility check) of the ATTAS elevator maneuvers
# (Jategaonkar 2015, ch. 10, flight-data supplement fAttasElv1/2; ../shared/flight-data, not in
# users' clones): the longitudinal kinematic model driven by the recorded accelerometers and
# pitch-rate gyro at the c.g., fitted to the true airspeed, angle of attack at the c.g., pitch
# attitude and pressure altitude. Estimated: the biases of ax, az and q, the bias and scale
# factor of the alpha channel, and each maneuver's initial state. Still air is assumed (the wind
# is not separable from the biases in 25 s of wings-level flight).
#   flightid reconstruct datasets/experiments/attas-flight-path-reconstruction/experiment.yaml
model: ../../models/flight_path_reconstruction_longitudinal.yaml
time: time_s
data:
  - name: elv1
    file: ../../../../shared/flight-data/attas-short-period/attas_elv1.csv
  - name: elv2
    file: ../../../../shared/flight-data/attas-short-period/attas_elv2.csv
channels:
  ax: ax_mps2
  az: az_mps2
  q: q_radps
  V: V_mps
  alpha: alpha_rad
  theta: theta_rad
  h: altitude_m
  u: {expression: "V_mps*cos(alpha_rad)"}
  w: {expression: "V_mps*sin(alpha_rad)"}
fit:
  method: flight_path_reconstruction
  outputs: [V, alpha, theta, h]
  initial_state: estimate

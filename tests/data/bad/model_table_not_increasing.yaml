states: {alpha: rad, q: rad/s}
inputs: {de: rad}
parameters: {Ma: -4.0, Mq: -1.0}
tables:
  Mde: {breakpoints: [-10, 0, 0, 10], breakpoint_unit: deg, values: [1, 0, 0, -1], unit: 1/s^2}
equations:
  - alpha_dot = q
  - q_dot = Ma*alpha + Mq*q + Mde(de)
outputs: {alpha: rad, q: rad/s}

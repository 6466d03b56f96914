states: {alpha: rad, q: rad/s}
inputs: {de: rad}
parameters: {Ma: -4.0, Mq: -1.0}
tables:
  Cm: {breakpoints: [[-10, 0, 10], [-5, 5]], breakpoint_unit: [deg, deg], values: [[1, 0.5], [0, -0.5], [-1, -1.5]], unit: 1/s^2}
equations:
  - alpha_dot = q
  - q_dot = Ma*alpha + Mq*q + Cm(alpha, de)
outputs: {alpha: rad, q: rad/s}

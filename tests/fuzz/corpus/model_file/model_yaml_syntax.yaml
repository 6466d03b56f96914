states: {alpha: rad
equations: [alpha_dot = 0]

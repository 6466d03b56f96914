states: {x: "((((((rad^64)^64)^64)^64)^64)^64)"}
equations: [x_dot = x]
outputs: {x: m}

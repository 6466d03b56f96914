# A parameter name an equation cannot use, which a spreadsheet would take for a formula.
name: short_period_bias
description: Linear short-period model with bias terms (alpha-dot and q-dot equations)
states:
  alpha: rad
  q: rad/s
inputs:
  de: rad
parameters:
  Z0:  {value: -2.52504e-3, unit: rad/s}
  Za:  {value: -0.213832, unit: 1/s}
  Zq:  {value: 2.78189e-2, unit: "-"}
  Zde: {value: 0.166147, unit: 1/s}
  M0:  {value: 0.271618, unit: rad/s^2}
  Ma:  {value: -2.73646, unit: 1/s^2}
  Mq:  {value: -1.08034, unit: 1/s}
  "=HYPERLINK(1)":  {value: 1, unit: "-"}
  Mde: {value: -3.18940, unit: 1/s^2}
equations:
  - alpha_dot = Z0 + Za*alpha + (1 + Zq)*q + Zde*de
  - q_dot     = M0 + Ma*alpha + Mq*q + Mde*de
outputs:
  alpha: rad
  q: rad/s

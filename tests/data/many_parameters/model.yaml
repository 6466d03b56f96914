# Issue 21: 46 free parameters (the short-period model of tests/data/bad/support with 38 more
# polynomial terms in q_dot, each with the unit its term needs) fitted by multiple shooting: past 45
# unknowns a piece a multiple of the accumulation block long ended in SIGFPE (a rank update of
# depth 0 in NormalSums::Flush), and the multiple-shooting result failed the pipeline's check of its
# segments (SIGABRT). The fit need not converge in its few iterations; it must end with exit 0 or 1.
name: short_period_46_parameters
description: The short-period model with bias terms and 38 polynomial terms more in q_dot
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
  Mde: {value: -3.18940, unit: 1/s^2}
  K0:  {value: 0.0, unit: "rad^-1*s^-2"}
  K1:  {value: 0.0, unit: "rad^-2*s^-2"}
  K2:  {value: 0.0, unit: "rad^-1*s^-1"}
  K3:  {value: 0.0, unit: "rad^-2*s^-1"}
  K4:  {value: 0.0, unit: "rad^-3*s^-1"}
  K5:  {value: 0.0, unit: "rad^-1"}
  K6:  {value: 0.0, unit: "rad^-2"}
  K7:  {value: 0.0, unit: "rad^-3"}
  K8:  {value: 0.0, unit: "rad^-4"}
  K9:  {value: 0.0, unit: "rad^-2*s^1"}
  K10:  {value: 0.0, unit: "rad^-3*s^1"}
  K11:  {value: 0.0, unit: "rad^-4*s^1"}
  K12:  {value: 0.0, unit: "rad^-3*s^2"}
  K13:  {value: 0.0, unit: "rad^-4*s^2"}
  K14:  {value: 0.0, unit: "rad^-1*s^-2"}
  K15:  {value: 0.0, unit: "rad^-2*s^-2"}
  K16:  {value: 0.0, unit: "rad^-3*s^-2"}
  K17:  {value: 0.0, unit: "rad^-1*s^-1"}
  K18:  {value: 0.0, unit: "rad^-2*s^-1"}
  K19:  {value: 0.0, unit: "rad^-3*s^-1"}
  K20:  {value: 0.0, unit: "rad^-4*s^-1"}
  K21:  {value: 0.0, unit: "rad^-2"}
  K22:  {value: 0.0, unit: "rad^-3"}
  K23:  {value: 0.0, unit: "rad^-4"}
  K24:  {value: 0.0, unit: "rad^-3*s^1"}
  K25:  {value: 0.0, unit: "rad^-4*s^1"}
  K26:  {value: 0.0, unit: "rad^-4*s^2"}
  K27:  {value: 0.0, unit: "rad^-1*s^-2"}
  K28:  {value: 0.0, unit: "rad^-2*s^-2"}
  K29:  {value: 0.0, unit: "rad^-3*s^-2"}
  K30:  {value: 0.0, unit: "rad^-4*s^-2"}
  K31:  {value: 0.0, unit: "rad^-2*s^-1"}
  K32:  {value: 0.0, unit: "rad^-3*s^-1"}
  K33:  {value: 0.0, unit: "rad^-4*s^-1"}
  K34:  {value: 0.0, unit: "rad^-3"}
  K35:  {value: 0.0, unit: "rad^-4"}
  K36:  {value: 0.0, unit: "rad^-4*s^1"}
  K37:  {value: 0.0, unit: "rad^-2*s^-2"}
equations:
  - alpha_dot = Z0 + Za*alpha + (1 + Zq)*q + Zde*de
  - q_dot     = M0 + Ma*alpha + Mq*q + Mde*de + K0*de*de + K1*de*de*de + K2*q*de + K3*q*de*de + K4*q*de*de*de + K5*q*q + K6*q*q*de + K7*q*q*de*de + K8*q*q*de*de*de + K9*q*q*q + K10*q*q*q*de + K11*q*q*q*de*de + K12*q*q*q*q + K13*q*q*q*q*de + K14*alpha*de + K15*alpha*de*de + K16*alpha*de*de*de + K17*alpha*q + K18*alpha*q*de + K19*alpha*q*de*de + K20*alpha*q*de*de*de + K21*alpha*q*q + K22*alpha*q*q*de + K23*alpha*q*q*de*de + K24*alpha*q*q*q + K25*alpha*q*q*q*de + K26*alpha*q*q*q*q + K27*alpha*alpha + K28*alpha*alpha*de + K29*alpha*alpha*de*de + K30*alpha*alpha*de*de*de + K31*alpha*alpha*q + K32*alpha*alpha*q*de + K33*alpha*alpha*q*de*de + K34*alpha*alpha*q*q + K35*alpha*alpha*q*q*de + K36*alpha*alpha*q*q*q + K37*alpha*alpha*alpha
outputs:
  alpha: rad
  q: rad/s

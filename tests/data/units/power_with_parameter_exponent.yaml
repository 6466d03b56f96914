# Planted fault: a speed raised to a parameter (the thrust law kT rho V^lamT dT, whose kT can
# have no fixed unit; (V/VT)^lamT with a constant VT is dimensionless).
name: power_with_parameter_exponent
states: {V: m/s}
inputs: {dT: "-"}
parameters:
  kT:   {value: 3, unit: m^4/(kg*s^2)}
  lamT: {value: 0, unit: "-", free: false}
constants:
  rho: {value: 1.2, unit: kg/m^3}
equations:
  - V_dot = kT*rho*V^lamT*dT
outputs:
  V: m/s

# The NT-33A linear longitudinal model (nt33a_longitudinal_air_relative.yaml) with the gusts as
# states of the Dryden forming filters of MIL-F-8785C (flightid/simulate/turbulence.h), at
# h = 50 m and V = 228 ft/s: Lu = 202.29 m, Lw = 50 m, tau = L/V. Driven by white noise w of
# unit intensity (filter error's process noise, `process_noise: [ug, wg1]`):
#   ug' = -ug/tau_u + F_ug w1,          F_ug = sigma_u sqrt(2 V/Lu)
#   wg1' = -wg1/tau_w + F_wg1 w2,       F_wg1 = sigma_w sqrt(V/Lw)
#   wg2' = (wg1 - wg2)/tau_w,           wg = sqrt(3) wg1 + (1 - sqrt(3)) wg2,
# which realize H_u = sigma_u sqrt(2 Lu/(pi V))/(1 + tau_u s) and
# H_w = sigma_w sqrt(Lw/(pi V)) (1 + sqrt(3) tau_w s)/(1 + tau_w s)^2 for noise of intensity pi.
# Moderate turbulence there (sigma_w = 1.5433 m/s, sigma_u = 2.4592 m/s) is F_ug = 2.0384 m/s^1.5,
# F_wg1 = 1.8195 m/s^1.5; filter error estimates them with the derivatives. The scale lengths are
# held (constants).
name: nt33a_longitudinal_dryden
description: NT-33A linear longitudinal model, body axes, Dryden gust states (h = 50 m)
include: nt33a_longitudinal_air_relative.yaml
states:
  ug: m/s
  wg1: m/s
  wg2: m/s
constants:
  tau_u: {value: 2.910876108504175, unit: s}
  tau_w: {value: 0.7194824331169131, unit: s}
definitions:
  - wg = sqrt(3)*wg1 + (1 - sqrt(3))*wg2
equations:
  - ug_dot = -ug/tau_u
  - wg1_dot = -wg1/tau_w
  - wg2_dot = (wg1 - wg2)/tau_w

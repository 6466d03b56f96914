# The nonlinear 6-DOF model with Euler angles (six_dof_euler.yaml, six_dof_body.yaml) with the
# six gust components as outputs of the Dryden forming filters of MIL-F-8785C sec. 3.7.2 (carried
# over into MIL-HDBK-1797; the filter-error method with gust states: Jategaonkar 2015, ch. 5),
# whose states filter error estimates with their process noise (`process_noise: [ug, vg1, wg1,
# pg]`, white noises w_i of unit intensity). The filters are those `flightid simulate` flies
# (flightid/simulate/turbulence.h), a frozen field flown at V = 104.67 m/s: the light
# low-altitude turbulence at h = 150 m of datasets/flights/six-dof-turbulence, Lu = Lv =
# 287.188 m, Lw = 150 m, sigma_u = sigma_v = 0.95820 m/s, sigma_w = 0.77167 m/s, span b = 14.5 m;
# tau = L/V:
#   ug' = -ug/tau_u + F_ug w1                   H_u = sigma_u sqrt(2 Lu/(pi V))/(1 + tau_u s)
#   vg1' = -vg1/tau_v + F_vg1 w2,  vg2' = (vg1 - vg2)/tau_v,
#   vg = sqrt(3) vg1 + (1 - sqrt(3)) vg2       H_v = sigma_v sqrt(Lv/(pi V))
#                                                    (1 + sqrt(3) tau_v s)/(1 + tau_v s)^2
#   wg1', wg2', wg likewise with tau_w, F_wg1 w3 (H_w as H_v with sigma_w, Lw)
#   pg' = -pg/tp + F_pg w4,  tp = 4b/(pi V)    H_p = sigma_w sqrt(0.8/V) (pi/4b)^(1/6)
#                                                    Lw^(-1/3)/(1 + tp s)
#   qg = (s/V)/(1 + tp s) wg = (wg - wq)/(V tp),  wq' = (wg - wq)/tp        (qg = dwg/dx)
#   rg = -(s/V)/(1 + tr s) vg = -(vg - vr)/(V tr),  vr' = (vg - vr)/tr,  tr = 3b/(pi V)
# (H for white noise of intensity pi, as turbulence.h writes them). With unit-intensity noise the
# truth of the flight is F_ug = sigma_u sqrt(2V/Lu) = 0.81808 m/s^1.5, F_vg1 = sigma_v sqrt(V/Lv)
# = 0.57847 m/s^1.5, F_wg1 = sigma_w sqrt(V/Lw) = 0.64461 m/s^1.5 and F_pg = sqrt(pi) H_p(0)/tp =
# 0.078482 rad/s^1.5 (sigma_p = 0.0233 rad/s = 1.34 deg/s: the roll-rate gust is not negligible
# against the 0.05 deg/s noise of the rate gyro, since Lp = -2.1 1/s turns it into a roll
# moment). The rotary gusts qg and rg have no noise of their own: they follow from wg and vg.
# The time constants and V are constants (held); filter error estimates the four F.
name: six_dof_dryden
description: Nonlinear 6-DOF model with Euler angles and Dryden gust states (MIL-F-8785C, h = 150 m)
include: six_dof_euler.yaml
states:
  ug: m/s
  vg1: m/s
  vg2: m/s
  wg1: m/s
  wg2: m/s
  pg: rad/s
  vr: m/s
  wq: m/s
constants:
  tau_u: {value: 2.7437455081153495, unit: s}
  tau_v: {value: 2.7437455081153495, unit: s}
  tau_w: {value: 1.4330753797649756, unit: s}
  tp: {value: 0.1763826635966357, unit: s}
  tr: {value: 0.1322869976974768, unit: s}
  Vg: {value: 104.67, unit: m/s}
definitions:
  - vg = sqrt(3)*vg1 + (1 - sqrt(3))*vg2
  - wg = sqrt(3)*wg1 + (1 - sqrt(3))*wg2
  - qg = (wg - wq)/(Vg*tp)
  - rg = -(vg - vr)/(Vg*tr)
equations:
  - ug_dot = -ug/tau_u
  - vg1_dot = -vg1/tau_v
  - vg2_dot = (vg1 - vg2)/tau_v
  - wg1_dot = -wg1/tau_w
  - wg2_dot = (wg1 - wg2)/tau_w
  - pg_dot = -pg/tp
  - vr_dot = (vg - vr)/tr
  - wq_dot = (wg - wq)/tp

# rss_short_period_airframe.yaml with start values that know the airframe is unstable: every
# derivative 30 % above its truth (datasets/aircraft/rss-fighter), Ma = U0 Mw = +3.9 1/s^2,
# open-loop roots +0.6748 and -3.2748 1/s. Flown by the measured elevator of a closed-loop record
# without the controller's feedback, this start model runs away from the data within seconds.
name: rss_short_period_airframe_unstable_start
description: Short period of an unstable airframe, start values 30 % above the truth
include: rss_short_period_dynamics.yaml
inputs:
  de: rad
parameters:
  Zw:  {value: -1.3, unit: 1/s}
  Zde: {value: -19.5, unit: m/s^2}
  Mw:  {value: 0.026, unit: 1/(m*s)}
  Mq:  {value: -1.3, unit: 1/s}
  Mde: {value: -15.6, unit: 1/s^2}

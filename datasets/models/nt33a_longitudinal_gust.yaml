# The NT-33A linear longitudinal model (nt33a_longitudinal_air_relative.yaml) with the gust
# velocities as inputs: what `flightid simulate` flies through Dryden turbulence
# (datasets/flights/nt33a-longitudinal-turbulence), and what output error fits with the gusts
# unknown (held at zero).
name: nt33a_longitudinal_gust
description: NT-33A linear longitudinal model, body axes, gust velocity inputs
include: nt33a_longitudinal_air_relative.yaml
inputs:
  ug: m/s
  wg: m/s

// Model files: YAML declaring a model's states, inputs, parameters, constants,
// intermediate definitions, state equations and observation (output) equations.
// Example (datasets/models/short_period_bias.yaml):
//
//   name: short_period_bias
//   states:     {alpha: rad, q: rad/s}
//   inputs:     {de: rad}
//   parameters:
//     Za:  {value: -0.5, unit: 1/s}
//     Mq:  {value: -1.0, unit: 1/s, bounds: [-20, 0], prior: {value: -1.2,
//     sigma: 0.5}} Zq:  {value: 0.0, unit: "-", free: false}
//   constants:  {g: {value: 9.80665, unit: m/s^2}}
//   definitions:
//     - qbar = 0.5*rho*V^2
//   equations:
//     - alpha_dot = Z0 + Za*alpha + (1 + Zq)*q + Zde*de
//     - q_dot     = M0 + Ma*alpha + Mq*q + Mde*de
//   outputs:
//     alpha: rad                      (the state of that name)
//     qdot: {unit: rad/s^2, equation: q_dot}
//
// Values are converted to SI with their units. Errors (YAML syntax, unknown
// keys, units) name the file, line and column; expression errors are found when
// the model is compiled (flightid/models/compiled_model.h) with the same
// precision.
#pragma once

#include <string>

#include "flightid/core/model_definition.h"

namespace flightid::io {

ModelDefinition ReadModelFile(const std::string& path);
ModelDefinition ParseModelFile(const std::string& text,
                               const std::string& path);

}  // namespace flightid::io

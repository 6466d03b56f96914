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
// Lookup tables for nonlinear data are called like functions, 1-D or 2-D
// (flightid/core/expression.h, LookupTable):
//   tables:
//     CL_table: {breakpoints: [-4, 0, 8, 16], breakpoint_unit: deg,
//                values: [-0.2, 0.1, 0.7, 1.1]}
//     Cm_table: {breakpoints: [[-4, 0, 8], [-10, 10]], breakpoint_unit: [deg,
//                deg], values: [[..2..], [..2..], [..2..]]}   (a row per x)
//   definitions: [CL = CL_table(alpha), Cm = Cm_table(alpha, de)]
// and `include: [common.yaml]` takes another file's declarations first (paths
// relative to this file), as the 6-DOF models share their aerodynamics
// (datasets/models/six_dof_body.yaml).
//
// Values are converted to SI with their units. Errors (YAML syntax, unknown
// keys, units) name the file, line and column; expression errors are found when
// the model is compiled (flightid/models/compiled_model.h) with the same
// precision.
#pragma once

#include <string>

#include "flightid/core/model_definition.h"
#include "flightid/io/input_file.h"

namespace flightid::io {

// The file and every file it includes must be regular files within
// limits.max_yaml_bytes (io/input_file.h).
ModelDefinition ReadModelFile(
    const std::string& path,
    const ReadLimits& limits = ReadLimits::FromEnvironment());
ModelDefinition ParseModelFile(
    const std::string& text,
    const std::string& path,
    const ReadLimits& limits = ReadLimits::FromEnvironment());

}  // namespace flightid::io

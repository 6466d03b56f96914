// Model files: YAML declaring a model's states, inputs, parameters, constants,
// intermediate definitions, state equations and observation (output) equations.
// clang-format off
// Example (datasets/models/short_period_bias.yaml):
//
//   name: short_period_bias
//   states:     {alpha: rad, q: rad/s}
//   inputs:     {de: rad}
//   parameters:
//     Z0:  {value: -2.5e-3, unit: rad/s}
//     Za:  {value: -0.5, unit: 1/s}
//     Zq:  {value: 0.0, unit: "-", free: false}
//     Zde: {value: 0.17, unit: 1/s}
//     M0:  {value: 0.27, unit: rad/s^2}
//     Ma:  {value: -2.7, unit: 1/s^2}
//     Mq:  {value: -1.0, unit: 1/s, bounds: [-20, 0], prior: {value: -1.2, sigma: 0.5}}
//     Mde: {value: -3.2, unit: 1/s^2}
//   constants:  {V: {value: 104.67, unit: m/s}}
//   definitions:
//     - w = V*alpha                   # vertical speed of the body (small alpha)
//   equations:
//     - alpha_dot = Z0 + Za*alpha + (1 + Zq)*q + Zde*de
//     - q_dot     = M0 + Ma*alpha + Mq*q + Mde*de
//   outputs:
//     alpha: rad                      # the state of that name
//     qdot: {unit: rad/s^2, equation: q_dot}
//     w: {unit: m/s, equation: w}
//
// Lookup tables for nonlinear data are called like functions, 1-D or 2-D
// (flightid/core/expression.h, LookupTable); a row of a 2-D table per
// breakpoint of its first argument:
//
// Example (datasets/models/table_model.yaml):
//
//   states:  {alpha: rad, q: rad/s}
//   inputs:  {de: deg}
//   parameters:
//     Mq: {value: -1.0, unit: 1/s}
//     kM: {value: 4.0, unit: 1/s^2}
//     kZ: {value: 0.8, unit: 1/s}
//   tables:
//     CL_table: {breakpoints: [-4, 0, 8, 16], breakpoint_unit: deg,
//                values: [-0.2, 0.1, 0.7, 1.1]}
//     Cm_table: {breakpoints: [[-4, 0, 8], [-10, 10]], breakpoint_unit: [deg, deg],
//                values: [[0.1, -0.2], [0.05, -0.25], [-0.1, -0.4]]}
//   definitions:                      # a block list: a flow list would split at
//     - CL = CL_table(alpha)          # the comma of Cm_table(alpha, de)
//     - Cm = Cm_table(alpha, de)
//   equations:
//     - alpha_dot = q - kZ*CL
//     - q_dot     = kM*Cm + Mq*q
//   outputs: {alpha: rad, q: rad/s}
// clang-format on
//
// `include: [common.yaml]` takes another file's declarations first (paths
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

// State-space files, so a user can bring a linearization from another tool to
// `flightid modes`:
//
// clang-format off
// Example (datasets/aircraft/nt33a/longitudinal_state_space.csv):
//
//   # NT-33A-like longitudinal body axes; any comment line starts with #
//   states,u,w,q,theta
//   state_units,ft/s,ft/s,rad/s,rad
//   inputs,de
//   input_units,rad
//   A,-0.0391,0.0815,0,-32.17
//   A,-0.3,-0.8,169.9,-1.0
//   A,0.0001,-0.04,-1.2,0
//   A,0,0,1,0
//   B,0.5
//   B,-14.9
//   B,-9.8
//   B,0
// clang-format on
//
// state_units and input_units are optional (SI as written when absent), as
// are inputs (and then B): one A line per state row, one B line per state row
// when there are inputs.
//
// Values are converted to SI: with x_si = Dx x and u_si = Du u, A_si = Dx A
// Dx^-1 and B_si = Dx B Du^-1. C = I, D = 0.
#pragma once

#include <string>

#include "flightid/core/state_space.h"
#include "flightid/io/input_file.h"

namespace flightid::io {

// True when the first non-comment line starts with "states,"; false also for
// a file ReadStateSpaceFile would refuse before reading it (not a regular
// file, larger than limits.max_yaml_bytes), so the table reader that runs
// next says why.
bool LooksLikeStateSpaceFile(
    const std::string& path,
    const ReadLimits& limits = ReadLimits::FromEnvironment());

// Throws InputError naming the file, line and column; the file must be a
// regular file of at most limits.max_yaml_bytes.
StateSpaceModel ReadStateSpaceFile(
    const std::string& path,
    const ReadLimits& limits = ReadLimits::FromEnvironment());

// The file text of A and B (SI, with their names and units), after `comment`
// lines; ReadStateSpaceFile reads it back to 17 significant digits.
std::string FormatStateSpaceFile(const StateSpaceModel& model,
                                 const std::string& comment);

}  // namespace flightid::io

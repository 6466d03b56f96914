// The linear model of `flightid linearize` as text: the states and inputs
// with their units, A, B, C, D with row and column names, and for an
// aircraft model its longitudinal and lateral blocks in stability axes, their
// modes, the dimensional derivatives read from them and how much the blocks
// leave out (flightid/models/aircraft_linearization.h).
#pragma once

#include <string>

#include "flightid/core/state_space.h"
#include "flightid/models/aircraft_linearization.h"

namespace flightid {

// `title`: the first line ("linearization of m.yaml at op.csv ...").
std::string FormatStateSpace(const StateSpaceModel& model,
                             const std::string& title);
// `source` names the model in the mode tables.
std::string FormatAircraftBlocks(const AircraftBlocks& blocks,
                                 const std::string& source);

}  // namespace flightid

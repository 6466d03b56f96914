// Linearization of a compiled model file (flightid/models/compiled_model.h)
// about a reference point (x0, u0), by automatic differentiation (ceres::Jet):
// A = df/dx, B = df/du, C = dh/dx, D = dh/du, exact to rounding, with the
// model's names and units. For the small-perturbation models of datasets/models
// the reference point is x0 = 0, u0 = 0.
#pragma once

#include <vector>

#include "flightid/core/state_space.h"
#include "flightid/models/compiled_model.h"

namespace flightid {

StateSpaceModel LinearizeModel(const CompiledModel& model,
                               const std::vector<double>& parameters,
                               const std::vector<double>& x0 = {},
                               const std::vector<double>& u0 = {});

}  // namespace flightid

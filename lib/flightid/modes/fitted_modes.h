// The modes of an identified model with their confidence intervals: the model
// file linearized at the estimates and an operating point
// (flightid/trim/operating_point.h), its modes classified
// (flightid/modes/modal_analysis.h), and their sigmas propagated from the
// covariance of the free model parameters (flightid/modes/mode_uncertainty.h).
// Shared by validation, reports and `flightid modes --parameters=DIR`.
#pragma once

#include <string>
#include <vector>

#include "flightid/core/fit_summary.h"
#include "flightid/core/state_space.h"
#include "flightid/models/compiled_model.h"
#include "flightid/modes/mode_uncertainty.h"

namespace flightid {

struct FittedModes {
  std::string model_name;
  StateSpaceModel linear;  // at the estimates and the operating point
  ModeFamily family = ModeFamily::kUnknown;
  std::vector<ModeWithUncertainty> modes;
};

// `x0`, `u0`: the operating point (empty: zero, as for the perturbation
// models). Throws NumericalError when the linearization is not finite there.
FittedModes ModesOfFit(const FitSummary& fit,
                       const CompiledModel& model,
                       const std::vector<double>& x0 = {},
                       const std::vector<double>& u0 = {});

// The table of modes with their 1-sigma intervals: eigenvalue, wn, zeta,
// 1/tau (the form `flightid validate` and `flightid modes --parameters`
// print).
std::string FormatModesWithUncertainty(
    const std::vector<ModeWithUncertainty>& modes);

}  // namespace flightid

// `flightid validate`: a fit's estimates and modes against a reference table.
// The modes are those of the identified model at its operating point
// (OperatingPointOf: zero for a linear model, the trim nearest the data's mean
// flight condition for a nonlinear one).
#pragma once

#include <string>

#include "flightid/pipeline/fitted_model.h"
#include "flightid/validate/validation.h"

namespace flightid {

struct FitValidation {
  ValidationReport report;
  FittedModes modes;
  OperatingPoint point;
};

// Reads the reference table; throws InputError for a table or name that does
// not fit, NumericalError when the model has no operating point.
FitValidation ValidateFit(const FittedModel& fitted,
                          const std::string& reference_table,
                          const ValidationOptions& options = {});

}  // namespace flightid

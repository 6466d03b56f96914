// A fit read back as a model: the FitSummary of a fit's folder
// (flightid/io/fit_files.h) with its model file compiled once, the estimates as
// the parameter values, and the operating point where the fit's linear model
// and modes are taken. What validate, report, predict, modes, linearize and
// simulate with --parameters=DIR use.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "flightid/core/fit_summary.h"
#include "flightid/models/compiled_model.h"
#include "flightid/modes/fitted_modes.h"
#include "flightid/trim/operating_point.h"

namespace flightid {

struct FittedModel {
  std::string folder;
  FitSummary fit;
  std::shared_ptr<const CompiledModel> model;
  // Every model parameter: the estimate where the fit has one, else the model
  // file's value.
  std::vector<double> values;
  // Notes for the user (a model file changed since the fit, ...).
  std::vector<std::string> notes;
};

// Reads DIR (fit.json and timehistories.csv) and compiles the model file it
// names. Throws InputError when DIR is not a complete fit folder or the model
// no longer has a parameter the fit estimated.
FittedModel LoadFittedModel(const std::string& folder);
// From a summary in memory (the pipeline's own fit).
FittedModel FittedModelOf(FitSummary fit,
                          std::shared_ptr<const CompiledModel> model,
                          const std::string& folder);

// The values of `model`'s parameters with a fit's estimates, matched by name
// (the model file's value where the fit has none): a fit's values in another
// model file of the same aircraft.
std::vector<double> ParameterValuesFor(const CompiledModel& model,
                                       const FitSummary& fit);

// A model file at its own parameter values, or at a fit's estimates: what
// `flightid trim`, `linearize` and `simulate` evaluate.
struct ModelAtValues {
  std::shared_ptr<const CompiledModel> model;
  std::vector<double> values;  // every model parameter, model order
  // "<model file>" or "<model file> with the estimates of DIR".
  std::string description;
  std::optional<FittedModel> fitted;  // with a fit's folder
};
// `model_file` at its values; with `fit_folder`, at the fit's estimates
// (ParameterValuesFor), the fit's own model file when `model_file` is empty.
// Throws InputError as LoadModelFile and LoadFittedModel do.
ModelAtValues LoadModelAtValues(const std::string& model_file,
                                const std::string& fit_folder);

// Where to linearize: zero for an affine (linear) model, whose linearization
// is the same everywhere; else the trim nearest the data's mean flight
// condition (flightid/trim/operating_point.h), from the time histories: a
// state's mean is that of the fitted output of its name, where there is one.
OperatingPoint OperatingPointOf(const FittedModel& fitted);

// The identified model's modes at `point` with their confidence intervals.
FittedModes ModesOf(const FittedModel& fitted, const OperatingPoint& point);

}  // namespace flightid

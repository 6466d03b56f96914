// Parameter values apart from model structure (Drake's named vectors, Ceres'
// caller-owned parameter blocks): a compiled model
// (flightid/models/compiled_model.h) holds names, units and equations; a
// ParameterSet holds what an identification changes — values, which are free,
// their bounds and priors — and is what a model is evaluated at. Changing a
// value never rebuilds a model.
//
// A set starts with the model parameters in model order (kind kModel, entry i
// is the model's parameter i); an identification problem appends the
// per-segment unknowns after them: initial states (kInitialState, "alpha0"),
// output biases (kBias, "bias_alpha") and noise terms (kNoise). The time
// shifts of channels (kShift, "shift_alpha"), estimated with `shift:
// estimate`, are unknowns of the problem common to every segment.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "flightid/core/model_definition.h"

namespace flightid {

enum class ParameterKind {
  kModel,         // a parameter of the model file ("parameter" in files)
  kInitialState,  // a segment's initial state ("initial_state")
  kBias,          // a segment's output bias ("bias")
  kNoise,         // a noise intensity, e.g. process noise ("noise")
  kShift,         // a channel's time shift, s ("shift"): the samples moved
                  // later by the value (flightid/identify/channel_shift.h)
};
std::string ToString(ParameterKind kind);
bool FromString(std::string_view name, ParameterKind* kind);

struct Parameter {
  std::string name;
  std::string unit;  // SI, as printed (DeclaredQuantity::DisplayUnit)
  ParameterKind kind = ParameterKind::kModel;
  std::string segment;  // the segment of a per-segment unknown, else ""
  // What the parameter stands for: the model parameter index (kModel), the
  // state index (kInitialState), the fitted-output index (kBias, kNoise), the
  // index into Experiment::shifts (kShift).
  int index = -1;
  double value = 0.0;  // SI
  bool free = true;
  std::optional<double> lower, upper;             // SI
  std::optional<double> prior_mean, prior_sigma;  // SI

  // "Mq" for a model parameter, "alpha0@3211" for a per-segment one: the name
  // in covariance tables and files.
  std::string Label() const;
};

class ParameterSet {
 public:
  ParameterSet() = default;
  explicit ParameterSet(std::vector<Parameter> parameters)
      : parameters_(std::move(parameters)) {}
  // The model parameters of a model file, as declared (start values).
  static ParameterSet FromDeclarations(
      const std::vector<ParameterDeclaration>& declarations);

  int size() const { return static_cast<int>(parameters_.size()); }
  bool empty() const { return parameters_.empty(); }
  const Parameter& operator[](int i) const {
    return parameters_[static_cast<size_t>(i)];
  }
  Parameter& operator[](int i) { return parameters_[static_cast<size_t>(i)]; }
  std::vector<Parameter>::const_iterator begin() const {
    return parameters_.begin();
  }
  std::vector<Parameter>::const_iterator end() const {
    return parameters_.end();
  }
  void Add(Parameter parameter) { parameters_.push_back(std::move(parameter)); }

  // The entry of that kind, name and segment, or -1.
  int Find(std::string_view name,
           ParameterKind kind = ParameterKind::kModel,
           std::string_view segment = {}) const;
  // The entry with that Label(), or -1.
  int FindLabel(std::string_view label) const;
  // The number of model parameters (the leading kModel entries).
  int num_model() const;
  // The values of the model parameters, in model order.
  std::vector<double> ModelValues() const;
  // Sets the value of model parameter `name`; false when there is none.
  bool SetValue(std::string_view name, double value);
  // The model parameters only (the per-segment unknowns dropped).
  ParameterSet ModelParameters() const;

 private:
  std::vector<Parameter> parameters_;
};

}  // namespace flightid

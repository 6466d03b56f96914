#include "flightid/core/parameter_set.h"

#include "flightid/core/enum_names.h"

namespace flightid {

namespace {
constexpr EnumName<ParameterKind> kKindNames[] = {
    {ParameterKind::kModel, "parameter"},
    {ParameterKind::kInitialState, "initial_state"},
    {ParameterKind::kBias, "bias"},
    {ParameterKind::kNoise, "noise"},
    {ParameterKind::kShift, "shift"},
};
}  // namespace

std::string ToString(ParameterKind kind) { return NameOf(kKindNames, kind); }
bool FromString(std::string_view name, ParameterKind* kind) {
  return ValueOf(kKindNames, name, kind);
}

std::string Parameter::Label() const {
  return segment.empty() ? name : name + "@" + segment;
}

ParameterSet ParameterSet::FromDeclarations(
    const std::vector<ParameterDeclaration>& declarations) {
  ParameterSet set;
  for (size_t i = 0; i < declarations.size(); ++i) {
    const ParameterDeclaration& d = declarations[i];
    Parameter p;
    p.name = d.name;
    p.unit = d.DisplayUnit();
    p.kind = ParameterKind::kModel;
    p.index = static_cast<int>(i);
    p.value = d.value;
    p.free = d.free;
    p.lower = d.lower;
    p.upper = d.upper;
    p.prior_mean = d.prior_value;
    p.prior_sigma = d.prior_sigma;
    set.Add(std::move(p));
  }
  return set;
}

int ParameterSet::Find(std::string_view name,
                       ParameterKind kind,
                       std::string_view segment) const {
  for (int i = 0; i < size(); ++i) {
    const Parameter& p = (*this)[i];
    if (p.kind == kind && p.name == name && p.segment == segment) return i;
  }
  return -1;
}

int ParameterSet::FindLabel(std::string_view label) const {
  for (int i = 0; i < size(); ++i) {
    if ((*this)[i].Label() == label) return i;
  }
  return -1;
}

int ParameterSet::num_model() const {
  int n = 0;
  while (n < size() && (*this)[n].kind == ParameterKind::kModel) ++n;
  return n;
}

std::vector<double> ParameterSet::ModelValues() const {
  std::vector<double> values;
  for (int i = 0; i < num_model(); ++i) values.push_back((*this)[i].value);
  return values;
}

bool ParameterSet::SetValue(std::string_view name, double value) {
  const int i = Find(name);
  if (i < 0) return false;
  (*this)[i].value = value;
  return true;
}

ParameterSet ParameterSet::ModelParameters() const {
  return ParameterSet(std::vector<Parameter>(
      parameters_.begin(), parameters_.begin() + num_model()));
}

}  // namespace flightid

// A model as the user declares it (flightid/io/model_file.h reads it from
// YAML): names with units, parameter start values and bounds, and the equations
// as text with their source location. flightid/models/compiled_model.h turns it
// into evaluable tapes.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "flightid/core/expression.h"
#include "flightid/core/units.h"

namespace flightid {

struct DeclaredQuantity {
  std::string name;
  std::string unit_text;  // as written
  Unit unit;
  SourceLocation where;
  // The unit to print: as written when it is already SI (factor 1), else the SI
  // unit.
  std::string DisplayUnit() const;
};

struct ParameterDeclaration : DeclaredQuantity {
  double value = 0.0;  // start value, SI
  bool free = true;
  std::optional<double> lower, upper;              // SI
  std::optional<double> prior_value, prior_sigma;  // SI
};

struct ConstantDeclaration : DeclaredQuantity {
  double value = 0.0;  // SI
};

struct EquationText {
  std::string target;           // "alpha_dot", "qbar", or an output name
  std::string expression;       // right-hand side
  SourceLocation where;         // of the first character of the right-hand side
  SourceLocation target_where;  // of the name before '='
};

struct OutputDeclaration : DeclaredQuantity {
  EquationText equation;
};

struct ModelDefinition {
  std::string name;
  std::string description;
  std::string file;
  std::vector<DeclaredQuantity> states, inputs;
  std::vector<ParameterDeclaration> parameters;
  std::vector<ConstantDeclaration> constants;
  std::vector<EquationText>
      definitions;  // intermediate values, any order (sorted by use)
  std::vector<EquationText> equations;  // "<state>_dot = ..."
  std::vector<OutputDeclaration> outputs;
  std::vector<LookupTable> tables;  // called in expressions by name
  // The files taken in by include:, resolved, in the order read.
  std::vector<std::string> includes;
};

}  // namespace flightid

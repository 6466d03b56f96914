#include "flightid/models/compiled_model.h"

#include <algorithm>
#include <functional>
#include <map>
#include <set>

#include "flightid/core/error.h"
#include "flightid/core/names.h"
#include "flightid/io/model_file.h"
#include "flightid/models/builtin_functions.h"
#include "flightid/models/unit_check.h"

namespace flightid {

namespace {

const std::set<std::string>& ReservedNames() {
  static const std::set<std::string> r = {
      "sin",  "cos", "tan", "asin", "acos", "atan", "atan2",
      "sqrt", "exp", "log", "abs",  "min",  "max"};
  return r;
}

}  // namespace

CompiledModel::CompiledModel(ModelDefinition d) : definition_(std::move(d)) {
  const ModelDefinition& m = definition_;
  const std::string& file = m.file;
  auto fail = [&](const SourceLocation& w, const std::string& message) -> void {
    throw InputError(w.file.empty() ? file : w.file, w.line, w.column, message);
  };
  if (m.states.empty())
    throw InputError(file, 0, 0, "the model declares no states");
  if (m.outputs.empty())
    throw InputError(file, 0, 0, "the model declares no outputs");

  for (const auto& t : m.tables) {
    if (ReservedNames().count(t.name))
      fail(t.where, "table '" + t.name +
                        "' has a function's name; choose "
                        "another name");
    for (const auto& u : m.tables) {
      if (&u != &t && u.name == t.name && u.where.line > t.where.line)
        fail(u.where, "duplicate table '" + u.name + "' (first on line " +
                          std::to_string(t.where.line) + ")");
    }
  }
  auto is_table = [&](const std::string& name) {
    for (const auto& t : m.tables) {
      if (t.name == name) return true;
    }
    return false;
  };
  // Symbols and their slots.
  std::map<std::string, int> slot;
  std::map<std::string, SourceLocation> declared_at;
  std::vector<std::string> known;
  auto declare = [&](const std::string& name, const SourceLocation& w, int s) {
    if (ReservedNames().count(name))
      fail(w, "'" + name + "' is a function name; choose another name");
    if (is_table(name))
      fail(w, "'" + name + "' is the name of a table; choose another name");
    if (declared_at.count(name)) {
      fail(w, "duplicate name '" + name + "' (first declared on line " +
                  std::to_string(declared_at[name].line) + ")");
    }
    declared_at[name] = w;
    if (s >= 0) slot[name] = s;
    known.push_back(name);
  };
  int next = 0;
  for (const auto& s : m.states) declare(s.name, s.where, next++);
  input_base_ = next;
  for (const auto& s : m.inputs) declare(s.name, s.where, next++);
  parameter_base_ = next;
  for (const auto& s : m.parameters) declare(s.name, s.where, next++);
  constant_base_ = next;
  for (const auto& s : m.constants) declare(s.name, s.where, next++);
  std::map<std::string, const EquationText*> definitions;
  for (const auto& e : m.definitions) {
    declare(e.target, e.target_where, -1);
    definitions[e.target] = &e;
  }

  // One equation per state.
  std::vector<const EquationText*> state_equation(m.states.size(), nullptr);
  for (const auto& e : m.equations) {
    const std::string suffix = "_dot";
    const bool has_suffix = e.target.size() > suffix.size() &&
                            e.target.compare(e.target.size() - suffix.size(),
                                             suffix.size(), suffix) == 0;
    const std::string state =
        has_suffix ? e.target.substr(0, e.target.size() - suffix.size()) : "";
    int index = -1;
    for (size_t i = 0; i < m.states.size(); ++i) {
      if (m.states[i].name == state) index = static_cast<int>(i);
    }
    if (index < 0) {
      std::vector<std::string> targets;
      for (const auto& s : m.states) targets.push_back(s.name + "_dot");
      fail(e.target_where,
           "'" + e.target +
               "' is not the derivative of a state (equations are written "
               "'<state>_dot = ...')" +
               DidYouMean(e.target, targets));
    }
    if (state_equation[static_cast<size_t>(index)]) {
      fail(e.target_where,
           "second equation for " + e.target + " (first on line " +
               std::to_string(
                   state_equation[static_cast<size_t>(index)]->where.line) +
               ")");
    }
    state_equation[static_cast<size_t>(index)] = &e;
  }
  for (size_t i = 0; i < m.states.size(); ++i) {
    if (!state_equation[i]) {
      fail(m.states[i].where,
           "state '" + m.states[i].name + "' has no equation (add '- " +
               m.states[i].name + "_dot = ...' under equations)");
    }
  }

  // Named constants, and definitions that reduce to constants, are folded at
  // compile time.
  std::map<std::string, double> constant_values;
  for (const auto& c : m.constants) constant_values[c.name] = c.value;
  TapeBuilder builder(next);
  builder.SetTables(m.tables);
  builder.SetFunctions(&BuiltinFunctions());
  // Definitions are compiled on first use, depth first; `visiting` finds
  // cycles.
  std::vector<std::string> visiting;
  std::function<int(const std::string&)> resolve;
  std::vector<std::string> output_known = known;
  bool outputs_section = false;
  std::map<std::string, int> derivative_slot;
  std::function<bool(const std::string&, double*)> constant;
  constant = [&](const std::string& name, double* value) {
    if (!constant_values.count(name) && definitions.count(name) &&
        !slot.count(name))
      resolve(name);
    const auto it = constant_values.find(name);
    if (it == constant_values.end()) return false;
    *value = it->second;
    return true;
  };
  auto compile = [&](const EquationText& e,
                     const std::vector<std::string>& names,
                     const std::string& target) {
    bool folded = false;
    double value = 0.0;
    const int s = builder.Compile(e.expression, e.where, resolve, names,
                                  constant, &folded, &value);
    if (folded && !target.empty()) constant_values[target] = value;
    return s;
  };
  resolve = [&](const std::string& name) -> int {
    if (const auto it = slot.find(name); it != slot.end()) return it->second;
    if (outputs_section) {
      if (const auto it = derivative_slot.find(name);
          it != derivative_slot.end())
        return it->second;
    }
    const auto def = definitions.find(name);
    if (def == definitions.end()) {
      return -1;
    }
    for (size_t i = 0; i < visiting.size(); ++i) {
      if (visiting[i] == name) {
        std::string cycle;
        for (size_t j = i; j < visiting.size(); ++j)
          cycle += visiting[j] + " -> ";
        fail(def->second->where, "circular definitions: " + cycle + name);
      }
    }
    visiting.push_back(name);
    const int s =
        compile(*def->second, outputs_section ? output_known : known, name);
    visiting.pop_back();
    slot[name] = s;
    return s;
  };
  for (size_t i = 0; i < m.states.size(); ++i) {
    const EquationText& e = *state_equation[i];
    const int s = compile(e, known, "");
    derivative_slots_.push_back(s);
    derivative_slot[m.states[i].name + "_dot"] = s;
    output_known.push_back(m.states[i].name + "_dot");
  }
  builder.MarkSection();
  outputs_section = true;
  for (const auto& o : m.outputs) {
    output_slots_.push_back(compile(o.equation, output_known, ""));
  }
  // Definitions nothing uses are still checked, so a typo in them is not
  // silently ignored.
  for (const auto& e : m.definitions) {
    if (!slot.count(e.target)) resolve(e.target);
  }
  tape_ = builder.Finish();
  dynamics_end_ = tape_.section_ends.front();
  HoistInvariants();
}

CompiledModel::CompiledModel(ModelDefinition d,
                             std::shared_ptr<const NativeDynamics> native)
    : definition_(std::move(d)), native_(std::move(native)) {
  const ModelDefinition& m = definition_;
  if (!native_) throw InputError(m.file, 0, 0, "no native model was given");
  if (m.states.empty())
    throw InputError(m.file, 0, 0, "the model declares no states");
  if (m.outputs.empty())
    throw InputError(m.file, 0, 0, "the model declares no outputs");
  // Workspace: [states | inputs | parameters | constants | x' | y].
  input_base_ = num_states();
  parameter_base_ = input_base_ + num_inputs();
  constant_base_ = parameter_base_ + num_parameters();
  int next = constant_base_ + static_cast<int>(m.constants.size());
  for (int i = 0; i < num_states(); ++i) derivative_slots_.push_back(next++);
  for (int i = 0; i < num_outputs(); ++i) output_slots_.push_back(next++);
  tape_.num_slots = next;
  tape_.section_ends = {0, 0, 0};
}

void CompiledModel::HoistInvariants() {
  // Each slot's dependence on (x, u): none (parameters, constants), affine, or
  // nonlinear. The tape is in SSA form (every temporary written once), so the
  // invariant instructions can move ahead of the others unchanged.
  constexpr unsigned char kInvariant = 0, kAffine = 1, kNonlinear = 2;
  std::vector<unsigned char> kind(static_cast<size_t>(tape_.num_slots),
                                  kInvariant);
  for (int i = 0; i < parameter_base_; ++i)
    kind[static_cast<size_t>(i)] = kAffine;  // states and inputs
  auto of = [&](int s) {
    return s >= 0 ? kind[static_cast<size_t>(s)] : kInvariant;
  };
  std::vector<Instruction> prologue, dynamics, outputs;
  for (size_t k = 0; k < tape_.code.size(); ++k) {
    const Instruction& i = tape_.code[k];
    const unsigned char a = of(i.a), b = of(i.b),
                        c = i.op == OpCode::kTable ? kInvariant : of(i.c);
    unsigned char d = kNonlinear;
    switch (i.op) {
      case OpCode::kCopy:
      case OpCode::kNeg:
        d = a;
        break;
      case OpCode::kAdd:
      case OpCode::kSub:
        d = std::max(a, b);
        break;
      case OpCode::kMul:
        d = a == kInvariant || b == kInvariant ? std::max(a, b) : kNonlinear;
        break;
      case OpCode::kMulAdd:
        d = a == kInvariant || b == kInvariant ? std::max(a, b) : kNonlinear;
        d = std::max(d, c);
        break;
      case OpCode::kDiv:
        d = b == kInvariant ? a : kNonlinear;
        break;
      default:  // functions, powers, min/max: invariant only when their
                // arguments are
        d = std::max(a, b) == kInvariant ? kInvariant : kNonlinear;
        break;
    }
    kind[static_cast<size_t>(i.dst)] = d;
    (d == kInvariant     ? prologue
     : k < dynamics_end_ ? dynamics
                         : outputs)
        .push_back(i);
  }
  affine_ = true;
  for (int s : derivative_slots_) affine_ = affine_ && of(s) != kNonlinear;
  for (int s : output_slots_) affine_ = affine_ && of(s) != kNonlinear;
  // The shape picks an unrolled product for small models (compiled_model.h,
  // AffineProduct); 0 is the general loop.
  affine_shape_ = !affine_           ? -1
                  : num_inputs() < 8 ? num_states() * 8 + num_inputs()
                                     : 0;
  prologue_end_ = prologue.size();
  dynamics_end_ = prologue_end_ + dynamics.size();
  tape_.code = std::move(prologue);
  tape_.code.insert(tape_.code.end(), dynamics.begin(), dynamics.end());
  tape_.code.insert(tape_.code.end(), outputs.begin(), outputs.end());
  tape_.section_ends = {prologue_end_, dynamics_end_, tape_.code.size()};
}

int CompiledModel::FindState(const std::string& name) const {
  for (int i = 0; i < num_states(); ++i) {
    if (definition_.states[static_cast<size_t>(i)].name == name) return i;
  }
  return -1;
}
int CompiledModel::FindInput(const std::string& name) const {
  for (int i = 0; i < num_inputs(); ++i) {
    if (definition_.inputs[static_cast<size_t>(i)].name == name) return i;
  }
  return -1;
}
int CompiledModel::FindParameter(const std::string& name) const {
  for (int i = 0; i < num_parameters(); ++i) {
    if (definition_.parameters[static_cast<size_t>(i)].name == name) return i;
  }
  return -1;
}
int CompiledModel::FindOutput(const std::string& name) const {
  for (int i = 0; i < num_outputs(); ++i) {
    if (definition_.outputs[static_cast<size_t>(i)].name == name) return i;
  }
  return -1;
}

std::shared_ptr<const CompiledModel> CompileCheckedModel(
    ModelDefinition definition) {
  // Compiled first: its structural errors (a duplicate name, an unknown symbol)
  // name the first cause, which a unit check of a malformed model would only
  // echo.
  auto model = std::make_shared<const CompiledModel>(std::move(definition));
  RequireConsistentUnits(model->definition());
  return model;
}

std::shared_ptr<const CompiledModel> LoadModelFile(const std::string& path) {
  return CompileCheckedModel(io::ReadModelFile(path));
}

}  // namespace flightid

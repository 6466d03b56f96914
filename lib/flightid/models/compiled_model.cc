#include "flightid/models/compiled_model.h"

#include <algorithm>
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <tuple>
#include <utility>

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

// A tape with each instruction that repeats an earlier one (the same
// operation on the same slots) removed and its readers sent to the earlier
// slot: the definitions a C++ class (native_model.h) computes again in Outputs
// (qbar, the coefficients), which a model file names once, and the
// sub-expressions equations repeat (a model file's sin(alpha) in two outputs,
// its alpha + sigmaT under a sine and a cosine). The outputs section runs
// after the dynamics section (BoundOutputs), and the tape is in SSA form, so
// the earlier slot holds the value. `derivatives` and `outputs` are renamed
// too. The same values: the same operation on the same operands. Before
// FuseSineCosine (kSinCos writes its b).
void RemoveRepeatedInstructions(Tape* tape,
                                std::vector<int>* derivatives,
                                std::vector<int>* outputs) {
  std::vector<int> renamed(static_cast<size_t>(tape->num_slots));
  for (size_t s = 0; s < renamed.size(); ++s) renamed[s] = static_cast<int>(s);
  auto rename = [&](int s) {
    return s >= 0 ? renamed[static_cast<size_t>(s)] : s;
  };
  std::map<std::tuple<OpCode, int, int, int>, int> seen;
  std::vector<Instruction> kept;
  size_t kept_dynamics = 0;
  const size_t dynamics_end = tape->section_ends.front();
  for (size_t k = 0; k < tape->code.size(); ++k) {
    Instruction i = tape->code[k];
    i.a = rename(i.a), i.b = rename(i.b);
    if (i.op != OpCode::kTable) i.c = rename(i.c);
    const auto key = std::make_tuple(i.op, i.a, i.b, i.c);
    if (const auto it = seen.find(key); it != seen.end()) {
      renamed[static_cast<size_t>(i.dst)] = it->second;
    } else {
      seen.emplace(key, i.dst);
      kept.push_back(i);
    }
    if (k < dynamics_end) kept_dynamics = kept.size();
  }
  tape->code = std::move(kept);
  tape->section_ends = {kept_dynamics, tape->code.size()};
  for (int& s : *derivatives) s = rename(s);
  for (int& s : *outputs) s = rename(s);
}

// The tape without the instructions marked `removed`, its end of the dynamics
// section moved with them.
void EraseInstructions(const std::vector<bool>& removed, Tape* tape) {
  const size_t dynamics_end = tape->section_ends.front();
  std::vector<Instruction> kept;
  size_t kept_dynamics = 0;
  for (size_t k = 0; k < tape->code.size(); ++k) {
    if (removed[k]) continue;
    kept.push_back(tape->code[k]);
    if (k < dynamics_end) kept_dynamics = kept.size();
  }
  tape->code = std::move(kept);
  tape->section_ends = {kept_dynamics, tape->code.size()};
}

// The sine and the cosine of one slot in one section computed by one kSinCos
// where the first of the two was: aircraft equations take both of most angles
// (alpha, theta, phi, gamma), and Ceres' sin and cos of a Jet each need both
// values, so the Jet tape evaluated two sincos where one does (a tenth of a
// nonlinear point-mass fit went into sin and cos, perf). glibc's sincos gives
// the bits of sin and of cos (20 million arguments compared), so the values
// are the same. The later instruction's slot is written earlier, which no
// reader sees (SSA: nothing reads a slot before the instruction that wrote
// it). After RemoveRepeatedInstructions, which leaves one sine and one cosine
// of a slot.
void FuseSineCosine(Tape* tape) {
  std::vector<Instruction>& code = tape->code;
  const size_t dynamics_end = tape->section_ends.front();
  auto section = [&](size_t k) { return k < dynamics_end ? 0 : 1; };
  // The first sine or cosine of (section, slot) not yet paired.
  std::map<std::tuple<int, OpCode, int>, size_t> first;
  std::vector<bool> removed(code.size(), false);
  for (size_t k = 0; k < code.size(); ++k) {
    const Instruction& i = code[k];
    if (i.op != OpCode::kSin && i.op != OpCode::kCos) continue;
    const OpCode other = i.op == OpCode::kSin ? OpCode::kCos : OpCode::kSin;
    const auto it = first.find({section(k), other, i.a});
    if (it == first.end()) {
      first.emplace(std::make_tuple(section(k), i.op, i.a), k);
      continue;
    }
    Instruction& pair = code[it->second];
    const int sine = i.op == OpCode::kSin ? i.dst : pair.dst;
    const int cosine = i.op == OpCode::kCos ? i.dst : pair.dst;
    pair = {OpCode::kSinCos, sine, i.a, cosine, -1};
    removed[k] = true;
    first.erase(it);
  }
  EraseInstructions(removed, tape);
}

// A tape with every product used once, by a sum in the same section, fused
// into one multiply-add (TapeBuilder::Finish fuses only a product right before
// its sum, and the order in which C++ evaluates the operands of a + b in a
// recorded class, native_model.h, is the compiler's); `live` are the slots read
// after the tape runs. The tape is in SSA form (each slot written once), so the
// operands of the product are still there at the sum.
void FuseMultiplyAdds(Tape* tape, const std::vector<int>& live) {
  // uses[s]: the instructions reading slot s, and the derivative and output
  // slots (read after the run); producer[s]: the instruction writing it.
  std::vector<int> uses(static_cast<size_t>(tape->num_slots), 0),
      producer(static_cast<size_t>(tape->num_slots), -1);
  std::vector<Instruction>& code = tape->code;
  for (size_t k = 0; k < code.size(); ++k) {
    const Instruction& i = code[k];
    for (int s : {i.a, i.b, i.op == OpCode::kTable ? -1 : i.c}) {
      if (s >= 0) ++uses[static_cast<size_t>(s)];
    }
    producer[static_cast<size_t>(i.dst)] = static_cast<int>(k);
  }
  for (int s : live) {
    if (s >= 0) ++uses[static_cast<size_t>(s)];
  }
  const size_t dynamics_end = tape->section_ends.front();
  auto section = [&](size_t k) { return k < dynamics_end ? 0 : 1; };
  std::vector<bool> removed(code.size(), false);
  for (size_t k = 0; k < code.size(); ++k) {
    Instruction& i = code[k];
    if (i.op != OpCode::kAdd) continue;
    // The right operand first, as the compiler's left-to-right parse fuses
    // it (either choice gives the same bits: the product is rounded, then
    // the sum, in the same order; jet_tape.h).
    for (const auto& [product, other] : {std::pair{i.b, i.a}, {i.a, i.b}}) {
      const int j = producer[static_cast<size_t>(product)];
      if (j < 0 || removed[static_cast<size_t>(j)] || product == other ||
          code[static_cast<size_t>(j)].op != OpCode::kMul ||
          uses[static_cast<size_t>(product)] != 1 ||
          section(static_cast<size_t>(j)) != section(k))
        continue;
      const Instruction& mul = code[static_cast<size_t>(j)];
      i = {OpCode::kMulAdd, i.dst, mul.a, mul.b, other};
      removed[static_cast<size_t>(j)] = true;
      break;
    }
  }
  EraseInstructions(removed, tape);
}

// The passes a tape goes through before HoistInvariants, the same for a
// model file's and a recorded class's: repeats removed, products fused into
// their sums, sines and cosines of one slot paired.
void PrepareTape(Tape* tape,
                 std::vector<int>* derivatives,
                 std::vector<int>* outputs) {
  RemoveRepeatedInstructions(tape, derivatives, outputs);
  std::vector<int> live = *derivatives;
  live.insert(live.end(), outputs->begin(), outputs->end());
  FuseMultiplyAdds(tape, live);
  FuseSineCosine(tape);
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
  PrepareTape(&tape_, &derivative_slots_, &output_slots_);
  dynamics_end_ = tape_.section_ends.front();
  HoistInvariants();
}

CompiledModel::CompiledModel(ModelDefinition d,
                             std::shared_ptr<const NativeDynamics> native)
    : definition_(std::move(d)), native_(std::move(native)), is_native_(true) {
  const ModelDefinition& m = definition_;
  if (!native_) throw InputError(m.file, 0, 0, "no native model was given");
  if (m.states.empty())
    throw InputError(m.file, 0, 0, "the model declares no states");
  if (m.outputs.empty())
    throw InputError(m.file, 0, 0, "the model declares no outputs");
  input_base_ = num_states();
  parameter_base_ = input_base_ + num_inputs();
  constant_base_ = parameter_base_ + num_parameters();
  int next = constant_base_ + static_cast<int>(m.constants.size());
  // Recorded onto the tape (native_model.h), then prepared as a model file's.
  std::vector<double> values;
  for (const auto& p : m.parameters) values.push_back(p.value);
  if (std::optional<internal::RecordedModel> recorded =
          native_->Record(num_states(), num_inputs(), values, num_outputs(),
                          next, &why_no_tape_)) {
    native_ = nullptr;
    tape_ = std::move(recorded->tape);
    derivative_slots_ = std::move(recorded->derivative_slots);
    output_slots_ = std::move(recorded->output_slots);
    PrepareTape(&tape_, &derivative_slots_, &output_slots_);
    dynamics_end_ = tape_.section_ends.front();
    HoistInvariants();
    return;
  }
  // Evaluated directly; workspace [states | inputs | parameters | constants |
  // x' | y].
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
      case OpCode::kSinCos:  // b is the cosine, written here
        d = a == kInvariant ? kInvariant : kNonlinear;
        kind[static_cast<size_t>(i.b)] = d;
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

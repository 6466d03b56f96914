#include "flightid/core/expression.h"

#include <cmath>
#include <map>

#include "flightid/core/error.h"
#include "flightid/core/expression_parser.h"
#include "flightid/core/names.h"

namespace flightid {

const std::map<std::string, FunctionInfo>& ExpressionFunctions() {
  static const std::map<std::string, FunctionInfo> f = {
      {"sin", {OpCode::kSin, 1}},     {"cos", {OpCode::kCos, 1}},
      {"tan", {OpCode::kTan, 1}},     {"asin", {OpCode::kAsin, 1}},
      {"acos", {OpCode::kAcos, 1}},   {"atan", {OpCode::kAtan, 1}},
      {"atan2", {OpCode::kAtan2, 2}}, {"sqrt", {OpCode::kSqrt, 1}},
      {"exp", {OpCode::kExp, 1}},     {"log", {OpCode::kLog, 1}},
      {"abs", {OpCode::kAbs, 1}},     {"min", {OpCode::kMin, 2}},
      {"max", {OpCode::kMax, 2}}};
  return f;
}

double FoldConstant(OpCode op, double a, double b) {
  switch (op) {
    case OpCode::kNeg:
      return -a;
    case OpCode::kAdd:
      return a + b;
    case OpCode::kSub:
      return a - b;
    case OpCode::kMul:
      return a * b;
    case OpCode::kDiv:
      return a / b;
    case OpCode::kPow:
      return std::pow(a, b);
    case OpCode::kSquare:
      return a * a;
    case OpCode::kCube:
      return a * a * a;
    case OpCode::kInverse:
      return 1.0 / a;
    case OpCode::kSin:
      return std::sin(a);
    case OpCode::kCos:
      return std::cos(a);
    case OpCode::kTan:
      return std::tan(a);
    case OpCode::kAsin:
      return std::asin(a);
    case OpCode::kAcos:
      return std::acos(a);
    case OpCode::kAtan:
      return std::atan(a);
    case OpCode::kAtan2:
      return std::atan2(a, b);
    case OpCode::kSqrt:
      return std::sqrt(a);
    case OpCode::kExp:
      return std::exp(a);
    case OpCode::kLog:
      return std::log(a);
    case OpCode::kAbs:
      return std::abs(a);
    case OpCode::kMin:
      return a < b ? a : b;
    case OpCode::kMax:
      return a > b ? a : b;
    default:
      return a;
  }
}

void FailAt(const SourceLocation& where,
            size_t at,
            const std::string& message) {
  throw InputError(where.file, where.line, where.column + static_cast<int>(at),
                   message);
}

// A value during compilation: a constant (folded, not yet in a slot) or a slot.
struct Operand {
  bool is_constant = false;
  double value = 0.0;
  int slot = -1;
};

// The parser's backend for TapeBuilder::Compile: emits tape instructions as
// the parse meets the nodes (no syntax tree), folding constant
// sub-expressions.
class TapeBackend {
 public:
  using Value = Operand;

  TapeBackend(TapeBuilder* builder,
              const SourceLocation& where,
              const std::function<int(const std::string&)>* resolve,
              const std::vector<std::string>* known,
              const std::function<bool(const std::string&, double*)>* constant)
      : builder_(builder),
        where_(where),
        resolve_(resolve),
        known_(known),
        constant_(constant) {}

  Operand Number(double value, TextSpan) {
    Operand o;
    o.is_constant = true;
    o.value = value;
    return o;
  }

  Operand Name(const std::string& name, TextSpan span) {
    Operand o;
    if (constant_ && *constant_ && (*constant_)(name, &o.value)) {
      o.is_constant = true;
      return o;
    }
    o.slot = (*resolve_)(name);
    if (o.slot < 0) {
      FailAt(where_, span.begin,
             "unknown symbol '" + name + "'" + DidYouMean(name, *known_));
    }
    return o;
  }

  Operand Group(const Operand& inner, TextSpan) { return inner; }

  Operand Power(const Operand& base, const Operand& exponent, TextSpan span) {
    if (exponent.is_constant && !base.is_constant) {
      if (exponent.value == 2.0) return Unary(OpCode::kSquare, base, span);
      if (exponent.value == 3.0) return Unary(OpCode::kCube, base, span);
      if (exponent.value == 1.0) return base;
      if (exponent.value == -1.0) return Unary(OpCode::kInverse, base, span);
      if (exponent.value == 0.5) return Unary(OpCode::kSqrt, base, span);
    }
    return Binary(OpCode::kPow, base, exponent, span);
  }

  Operand Table(int index, const std::vector<Operand>& args, TextSpan) {
    const LookupTable& t = builder_->tape_.tables[static_cast<size_t>(index)];
    const Operand& a = args[0];
    const Operand& b = args.size() > 1 ? args[1] : args[0];
    if (a.is_constant && b.is_constant) {
      Operand o;
      o.is_constant = true;
      o.value = t(a.value, b.value);
      return o;
    }
    Operand o;
    o.slot = builder_->Emit(OpCode::kTable, Materialize(a),
                            args.size() > 1 ? Materialize(b) : -1, index);
    return o;
  }

  Operand Inline(int index, const std::vector<Operand>& args, TextSpan span) {
    return ArgumentBinding<TapeBackend>::Expand(
        this, (*builder_->functions_)[static_cast<size_t>(index)], args, span);
  }

  Operand Unary(OpCode op, const Operand& x, TextSpan) {
    if (x.is_constant) {
      Operand o;
      o.is_constant = true;
      o.value = FoldConstant(op, x.value, 0.0);
      return o;
    }
    Operand o;
    o.slot = builder_->Emit(op, x.slot);
    return o;
  }

  Operand Binary(OpCode op, const Operand& a, const Operand& b, TextSpan) {
    if (a.is_constant && b.is_constant) {
      Operand o;
      o.is_constant = true;
      o.value = FoldConstant(op, a.value, b.value);
      return o;
    }
    // x * 1, x + 0, x / 1: no instruction.
    if (b.is_constant &&
        ((op == OpCode::kMul || op == OpCode::kDiv) && b.value == 1.0))
      return a;
    if (a.is_constant && op == OpCode::kMul && a.value == 1.0) return b;
    if (b.is_constant && (op == OpCode::kAdd || op == OpCode::kSub) &&
        b.value == 0.0)
      return a;
    if (a.is_constant && op == OpCode::kAdd && a.value == 0.0) return b;
    Operand o;
    o.slot = builder_->Emit(op, Materialize(a), Materialize(b));
    return o;
  }

 private:
  int Materialize(const Operand& x) {
    return x.is_constant ? builder_->Constant(x.value) : x.slot;
  }

  TapeBuilder* builder_;
  const SourceLocation& where_;
  const std::function<int(const std::string&)>* resolve_;
  const std::vector<std::string>* known_;
  const std::function<bool(const std::string&, double*)>* constant_;
};

namespace {

// The parser's backend for ReferencedNames: only the names.
class NamesBackend {
 public:
  struct Value {};
  Value Number(double, TextSpan) { return {}; }
  Value Name(const std::string& name, TextSpan) {
    names.push_back(name);
    return {};
  }
  Value Group(const Value&, TextSpan) { return {}; }
  Value Unary(OpCode, const Value&, TextSpan) { return {}; }
  Value Binary(OpCode, const Value&, const Value&, TextSpan) { return {}; }
  Value Power(const Value&, const Value&, TextSpan) { return {}; }
  Value Table(int, const std::vector<Value>&, TextSpan) { return {}; }
  Value Inline(int, const std::vector<Value>&, TextSpan) { return {}; }
  std::vector<std::string> names;
};

}  // namespace

TapeBuilder::TapeBuilder(int num_bound) : next_slot_(num_bound) {}

int TapeBuilder::NewSlot() { return next_slot_++; }

int TapeBuilder::Constant(double value) {
  for (const auto& [slot, v] : tape_.constants) {
    if (v == value) return slot;
  }
  const int slot = NewSlot();
  tape_.constants.push_back({slot, value});
  return slot;
}

int TapeBuilder::Emit(OpCode op, int a, int b, int c) {
  const int dst = NewSlot();
  tape_.code.push_back({op, dst, a, b, c});
  return dst;
}

void TapeBuilder::MarkSection() {
  tape_.section_ends.push_back(tape_.code.size());
}

void TapeBuilder::SetTables(std::vector<LookupTable> tables) {
  tape_.tables = std::move(tables);
}

void TapeBuilder::Copy(int dst, int src) {
  tape_.code.push_back({OpCode::kCopy, dst, src, -1, -1});
}

int TapeBuilder::Compile(const std::string& text,
                         const SourceLocation& where,
                         const std::function<int(const std::string&)>& resolve,
                         const std::vector<std::string>& known_names) {
  bool folded = false;
  double value = 0.0;
  return Compile(text, where, resolve, known_names, nullptr, &folded, &value);
}

int TapeBuilder::Compile(
    const std::string& text,
    const SourceLocation& where,
    const std::function<int(const std::string&)>& resolve,
    const std::vector<std::string>& known_names,
    const std::function<bool(const std::string&, double*)>& constant,
    bool* folded,
    double* value) {
  TapeBackend backend(this, where, &resolve, &known_names, &constant);
  const Operand result = ExpressionParser<TapeBackend>(
                             text, where, &backend, &tape_.tables, functions_)
                             .Parse();
  *folded = result.is_constant;
  *value = result.value;
  return result.is_constant ? Constant(result.value) : result.slot;
}

Tape TapeBuilder::Finish() {
  tape_.num_slots = next_slot_;
  // Fuse "t = a * b; d = t + c" into one multiply-add where t is used only
  // there.
  std::vector<int> uses(static_cast<size_t>(next_slot_), 0);
  for (const auto& i : tape_.code) {
    for (int s : {i.a, i.b, i.op == OpCode::kTable ? -1 : i.c}) {
      if (s >= 0) ++uses[static_cast<size_t>(s)];
    }
  }
  std::vector<Instruction> fused;
  std::vector<size_t> ends;
  size_t section = 0;
  for (size_t k = 0; k < tape_.code.size(); ++k) {
    while (section < tape_.section_ends.size() &&
           tape_.section_ends[section] == k) {
      ends.push_back(fused.size());
      ++section;
    }
    const Instruction& i = tape_.code[k];
    const bool section_start = !ends.empty() && ends.back() == fused.size();
    if (i.op == OpCode::kAdd && !fused.empty() && !section_start) {
      const Instruction& prev = fused.back();
      if (prev.op == OpCode::kMul && uses[static_cast<size_t>(prev.dst)] == 1 &&
          (i.a == prev.dst || i.b == prev.dst)) {
        const int other = i.a == prev.dst ? i.b : i.a;
        if (other != prev.dst) {
          const Instruction mul_add{OpCode::kMulAdd, i.dst, prev.a, prev.b,
                                    other};
          fused.back() = mul_add;
          continue;
        }
      }
    }
    fused.push_back(i);
  }
  while (section < tape_.section_ends.size()) {
    ends.push_back(fused.size());
    ++section;
  }
  ends.push_back(fused.size());
  tape_.code = std::move(fused);
  tape_.section_ends = ends;
  return tape_;
}

std::vector<std::string> ReferencedNames(const std::string& text,
                                         const SourceLocation& where) {
  NamesBackend backend;
  ExpressionParser<NamesBackend>(text, where, &backend, nullptr).Parse();
  return backend.names;
}

}  // namespace flightid

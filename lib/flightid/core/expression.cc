#include "flightid/core/expression.h"

#include <cctype>
#include <charconv>
#include <cstdlib>
#include <map>

#include "flightid/core/error.h"
#include "flightid/core/names.h"

namespace flightid {

namespace {

struct FunctionInfo {
  OpCode op;
  int arity;
};

const std::map<std::string, FunctionInfo>& Functions() {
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

double Fold(OpCode op, double a, double b) {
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

}  // namespace

// A value during compilation: a constant (folded, not yet in a slot) or a slot.
struct Operand {
  bool is_constant = false;
  double value = 0.0;
  int slot = -1;
};

// Recursive-descent parser that emits tape instructions as it goes (no syntax
// tree), folding constant sub-expressions. With a null builder it only parses
// and collects names.
class ExpressionParser {
 public:
  ExpressionParser(const std::string& text,
                   const SourceLocation& where,
                   TapeBuilder* builder,
                   const std::function<int(const std::string&)>* resolve,
                   const std::vector<std::string>* known,
                   const std::function<bool(const std::string&, double*)>*
                       constant = nullptr)
      : text_(text),
        where_(where),
        builder_(builder),
        resolve_(resolve),
        known_(known),
        constant_(constant) {}

  Operand Parse() {
    SkipSpace();
    if (pos_ >= text_.size()) Fail(pos_, "empty expression");
    Operand result = Expression();
    SkipSpace();
    if (pos_ < text_.size()) {
      Fail(pos_, "unexpected '" + std::string(1, text_[pos_]) +
                     "' (expected an operator or the end)");
    }
    return result;
  }

  const std::vector<std::string>& names() const { return names_; }

 private:
  Operand Expression() {
    Operand left = Term();
    for (;;) {
      SkipSpace();
      if (pos_ >= text_.size() || (text_[pos_] != '+' && text_[pos_] != '-'))
        return left;
      const OpCode op = text_[pos_++] == '+' ? OpCode::kAdd : OpCode::kSub;
      left = Binary(op, left, Term());
    }
  }

  Operand Term() {
    Operand left = Unary();
    for (;;) {
      SkipSpace();
      if (pos_ >= text_.size() || (text_[pos_] != '*' && text_[pos_] != '/'))
        return left;
      const OpCode op = text_[pos_++] == '*' ? OpCode::kMul : OpCode::kDiv;
      left = Binary(op, left, Unary());
    }
  }

  // Nesting deeper than this is refused, not recursed into: a hand-typed model
  // never needs it, and a hostile file must not exhaust the stack.
  static constexpr int kMaxDepth = 200;
  struct DepthGuard {
    DepthGuard(ExpressionParser* p, size_t at) : parser(p) {
      if (++parser->depth_ > kMaxDepth) {
        parser->Fail(at, "expression nested more than " +
                             std::to_string(kMaxDepth) + " levels deep");
      }
    }
    ~DepthGuard() { --parser->depth_; }
    ExpressionParser* parser;
  };

  Operand Unary() {
    const DepthGuard guard(this, pos_);
    SkipSpace();
    if (pos_ < text_.size() && (text_[pos_] == '-' || text_[pos_] == '+')) {
      const bool negate = text_[pos_++] == '-';
      Operand x = Unary();
      return negate ? UnaryOp(OpCode::kNeg, x) : x;
    }
    return Power();
  }

  Operand Power() {
    Operand base = Primary();
    SkipSpace();
    if (pos_ < text_.size() && text_[pos_] == '^') {
      ++pos_;
      Operand exponent = Unary();
      if (exponent.is_constant && !base.is_constant) {
        if (exponent.value == 2.0) return UnaryOp(OpCode::kSquare, base);
        if (exponent.value == 3.0) return UnaryOp(OpCode::kCube, base);
        if (exponent.value == 1.0) return base;
        if (exponent.value == -1.0) return UnaryOp(OpCode::kInverse, base);
        if (exponent.value == 0.5) return UnaryOp(OpCode::kSqrt, base);
      }
      return Binary(OpCode::kPow, base, exponent);
    }
    return base;
  }

  Operand Primary() {
    SkipSpace();
    if (pos_ >= text_.size())
      Fail(pos_, "expected a number, a name or '(' at the end");
    const char c = text_[pos_];
    if (c == '(') {
      const size_t open = pos_++;
      Operand inner = Expression();
      SkipSpace();
      if (pos_ >= text_.size() || text_[pos_] != ')')
        Fail(open, "unbalanced '(': no matching ')'");
      ++pos_;
      return inner;
    }
    if (std::isdigit(static_cast<unsigned char>(c)) || c == '.')
      return Number();
    if (std::isalpha(static_cast<unsigned char>(c)) || c == '_')
      return NameOrCall();
    Fail(pos_, "unexpected '" + std::string(1, c) +
                   "' (expected a number, a name or '(')");
    return {};
  }

  Operand Number() {
    const size_t start = pos_;
    while (pos_ < text_.size() &&
           (std::isdigit(static_cast<unsigned char>(text_[pos_])) ||
            text_[pos_] == '.'))
      ++pos_;
    if (pos_ < text_.size() && (text_[pos_] == 'e' || text_[pos_] == 'E')) {
      size_t p = pos_ + 1;
      if (p < text_.size() && (text_[p] == '+' || text_[p] == '-')) ++p;
      if (p < text_.size() &&
          std::isdigit(static_cast<unsigned char>(text_[p]))) {
        pos_ = p;
        while (pos_ < text_.size() &&
               std::isdigit(static_cast<unsigned char>(text_[pos_])))
          ++pos_;
      }
    }
    const std::string token = text_.substr(start, pos_ - start);
    char* end = nullptr;
    const double v = std::strtod(token.c_str(), &end);
    if (end != token.c_str() + token.size())
      Fail(start, "malformed number '" + token + "'");
    Operand o;
    o.is_constant = true;
    o.value = v;
    return o;
  }

  Operand NameOrCall() {
    const size_t start = pos_;
    while (pos_ < text_.size() &&
           (std::isalnum(static_cast<unsigned char>(text_[pos_])) ||
            text_[pos_] == '_')) {
      ++pos_;
    }
    const std::string name = text_.substr(start, pos_ - start);
    SkipSpace();
    if (pos_ < text_.size() && text_[pos_] == '(') {
      const auto f = Functions().find(name);
      int table = -1;
      if (f == Functions().end() && builder_) {
        const auto& tables = builder_->tape_.tables;
        for (size_t t = 0; t < tables.size(); ++t) {
          if (tables[t].name == name) table = static_cast<int>(t);
        }
        if (table < 0) {
          std::vector<std::string> fn;
          for (const auto& [n, info] : Functions()) fn.push_back(n);
          for (const auto& t : tables) fn.push_back(t.name);
          Fail(start, "unknown function '" + name + "'" + DidYouMean(name, fn));
        }
      }
      ++pos_;
      std::vector<Operand> args;
      SkipSpace();
      if (pos_ < text_.size() && text_[pos_] == ')') {
        ++pos_;
      } else {
        for (;;) {
          args.push_back(Expression());
          SkipSpace();
          if (pos_ < text_.size() && text_[pos_] == ',') {
            ++pos_;
            continue;
          }
          if (pos_ < text_.size() && text_[pos_] == ')') {
            ++pos_;
            break;
          }
          Fail(pos_, "expected ',' or ')' in the arguments of " + name);
        }
      }
      // Names only (ReferencedNames): any function; the compiler checks it.
      if (!builder_) return {};
      if (table >= 0) return Table(table, args, start);
      if (static_cast<int>(args.size()) != f->second.arity) {
        Fail(start, name + " takes " + std::to_string(f->second.arity) +
                        " argument" + (f->second.arity == 1 ? "" : "s") +
                        ", got " + std::to_string(args.size()));
      }
      return args.size() == 1 ? UnaryOp(f->second.op, args[0])
                              : Binary(f->second.op, args[0], args[1]);
    }
    names_.push_back(name);
    Operand o;
    if (!builder_) return o;
    if (constant_ && *constant_ && (*constant_)(name, &o.value)) {
      o.is_constant = true;
      return o;
    }
    o.slot = (*resolve_)(name);
    if (o.slot < 0)
      Fail(start, "unknown symbol '" + name + "'" + DidYouMean(name, *known_));
    return o;
  }

  Operand Table(int index, const std::vector<Operand>& args, size_t start) {
    const LookupTable& t = builder_->tape_.tables[static_cast<size_t>(index)];
    if (static_cast<int>(args.size()) != t.arity()) {
      Fail(start, "table " + t.name + " is " + std::to_string(t.arity()) +
                      "-D: it takes " + std::to_string(t.arity()) +
                      " argument" + (t.arity() == 1 ? "" : "s") + ", got " +
                      std::to_string(args.size()));
    }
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

  Operand UnaryOp(OpCode op, const Operand& x) {
    if (x.is_constant) {
      Operand o;
      o.is_constant = true;
      o.value = op == OpCode::kSquare    ? x.value * x.value
                : op == OpCode::kCube    ? x.value * x.value * x.value
                : op == OpCode::kInverse ? 1.0 / x.value
                                         : Fold(op, x.value, 0.0);
      return o;
    }
    if (!builder_) return x;
    Operand o;
    o.slot = builder_->Emit(op, x.slot);
    return o;
  }

  Operand Binary(OpCode op, const Operand& a, const Operand& b) {
    if (a.is_constant && b.is_constant) {
      Operand o;
      o.is_constant = true;
      o.value = Fold(op, a.value, b.value);
      return o;
    }
    if (!builder_) return a.is_constant ? b : a;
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

  int Materialize(const Operand& x) {
    return x.is_constant ? builder_->Constant(x.value) : x.slot;
  }

  void SkipSpace() {
    while (pos_ < text_.size() &&
           std::isspace(static_cast<unsigned char>(text_[pos_])))
      ++pos_;
  }

  [[noreturn]] void Fail(size_t at, const std::string& message) {
    throw InputError(where_.file, where_.line,
                     where_.column + static_cast<int>(at), message);
  }

  const std::string& text_;
  const SourceLocation& where_;
  TapeBuilder* builder_;
  const std::function<int(const std::string&)>* resolve_;
  const std::vector<std::string>* known_;
  const std::function<bool(const std::string&, double*)>* constant_;
  size_t pos_ = 0;
  int depth_ = 0;
  std::vector<std::string> names_;
};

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
  ExpressionParser parser(text, where, this, &resolve, &known_names, &constant);
  const Operand result = parser.Parse();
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
  ExpressionParser parser(text, where, nullptr, nullptr, nullptr);
  parser.Parse();
  return parser.names();
}

}  // namespace flightid

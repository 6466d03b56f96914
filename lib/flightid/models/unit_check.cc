#include "flightid/models/unit_check.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <map>
#include <optional>
#include <tuple>

#include "flightid/core/error.h"
#include "flightid/core/expression_parser.h"
#include "flightid/core/names.h"
#include "flightid/models/builtin_functions.h"

namespace flightid {

namespace {

// A unit as the analysis tracks it: the dimension, which decides, and the
// exponent of rad, which only messages print.
struct Quantity {
  Dimension dimension;
  int angle = 0;
};

Quantity Of(const Unit& u) { return {u.dimension, u.angle}; }
Quantity operator*(const Quantity& a, const Quantity& b) {
  return {a.dimension * b.dimension, a.angle + b.angle};
}
Quantity operator/(const Quantity& a, const Quantity& b) {
  return {a.dimension / b.dimension, a.angle - b.angle};
}
bool Conform(const Quantity& a, const Quantity& b) {
  return a.dimension == b.dimension;
}

const Quantity kNone{};
const Quantity kRadian{dim::kNone, 1};
const Quantity kSecond{dim::kTime, 0};

// SI symbols, rad among them: "kg*m/s^2", "rad/s^2", "1/rad", "-".
std::string Text(const Quantity& q) {
  const Dimension& d = q.dimension;
  return UnitSymbol({{"kg", d.mass},
                     {"m", d.length},
                     {"K", d.temperature},
                     {"rad", q.angle},
                     {"s", d.time}});
}

// A term of a sum whose terms do not all conform, not yet judged: it gives
// factor*unit to the enclosing expression.
struct Term {
  TextSpan span;
  Quantity unit;
  Quantity factor;
};

// The backend's value of a sub-expression.
struct UnitValue {
  TextSpan span;
  Quantity unit;     // when not `any` and `terms` is empty
  bool any = false;  // conforms to every unit: the literal 0, or a
                     // part already reported
  std::optional<double> constant;  // known at compile time (folded)
  std::vector<Term> terms;         // an unlike sum
};

// What a place needs: the unit, and the words for it ("the equation").
struct Need {
  Quantity unit;
  std::string subject;
};

class Checker;

// The parser's backend for dimensional analysis of one expression.
class UnitBackend {
 public:
  using Value = UnitValue;

  UnitBackend(Checker* checker, const EquationText& e)
      : checker_(checker), e_(e) {}

  UnitValue Number(double value, TextSpan span) {
    UnitValue v;
    v.span = span;
    v.constant = value;
    v.any = value == 0.0;
    return v;
  }
  UnitValue Name(const std::string& name, TextSpan span);
  UnitValue Group(const UnitValue& inner, TextSpan span) {
    UnitValue v = inner;
    v.span = span;
    return v;
  }
  UnitValue Unary(OpCode op, const UnitValue& x, TextSpan span);
  UnitValue Binary(OpCode op,
                   const UnitValue& a,
                   const UnitValue& b,
                   TextSpan span);
  UnitValue Power(const UnitValue& base,
                  const UnitValue& exponent,
                  TextSpan span);
  UnitValue Table(int index, const std::vector<UnitValue>& args, TextSpan span);
  UnitValue Inline(int index,
                   const std::vector<UnitValue>& args,
                   TextSpan span);

  // `v` as one unit: the terms of an unlike sum that do not give what `need`
  // asks (or, without a need, what most terms give) are reported; a value of
  // one unit that does not conform to `need` is reported whole.
  UnitValue Judge(const UnitValue& v, const std::optional<Need>& need);

 private:
  UnitValue Sum(const UnitValue& a, const UnitValue& b, TextSpan span);
  UnitValue Product(const UnitValue& a,
                    const UnitValue& b,
                    bool divide,
                    TextSpan span);
  UnitValue TwoLike(OpCode op,
                    const UnitValue& a,
                    const UnitValue& b,
                    TextSpan span);
  void Report(TextSpan span,
              const Quantity* found,
              const std::string& needed,
              const std::string& message);
  std::string TextOf(TextSpan span) const {
    return e_.expression.substr(span.begin, span.end - span.begin);
  }

  Checker* checker_;
  const EquationText& e_;
};

struct Symbol {
  Quantity unit;
  std::optional<double> constant;
  bool any = false;
};

class Checker {
 public:
  explicit Checker(const ModelDefinition& m) : m_(m) {
    auto declare = [&](const std::string& name, const Symbol& s) {
      if (symbols_.emplace(name, s).second) known_.push_back(name);
    };
    for (const auto& s : m.states) declare(s.name, {Of(s.unit), {}});
    for (const auto& s : m.inputs) declare(s.name, {Of(s.unit), {}});
    for (const auto& s : m.parameters) declare(s.name, {Of(s.unit), {}});
    for (const auto& s : m.constants) declare(s.name, {Of(s.unit), s.value});
    for (const auto& e : m.definitions) {
      if (definitions_.emplace(e.target, &e).second) known_.push_back(e.target);
    }
    for (const auto& s : m.states) {
      derivatives_.emplace(s.name + "_dot", Symbol{Of(s.unit) / kSecond, {}});
      known_.push_back(s.name + "_dot");
    }
  }

  std::vector<UnitProblem> Run() {
    for (const auto& e : m_.equations) {
      const auto d = derivatives_.find(e.target);
      if (d == derivatives_.end()) continue;  // CompiledModel refuses it
      Check(e, Need{d->second.unit, "the equation"});
    }
    for (const auto& o : m_.outputs)
      Check(o.equation, Need{Of(o.unit), "output " + o.name});
    for (const auto& e : m_.definitions) Definition(e.target);
    std::stable_sort(
        problems_.begin(), problems_.end(),
        [](const UnitProblem& a, const UnitProblem& b) {
          return std::tie(a.where.file, a.where.line, a.where.column) <
                 std::tie(b.where.file, b.where.line, b.where.column);
        });
    return problems_;
  }

  // The unit of a name; throws for an unknown one.
  Symbol Resolve(const std::string& name,
                 const EquationText& e,
                 TextSpan span) {
    if (const auto it = symbols_.find(name); it != symbols_.end())
      return it->second;
    if (const auto it = derivatives_.find(name); it != derivatives_.end())
      return it->second;
    if (definitions_.count(name)) return Definition(name);
    FailAt(e.where, span.begin,
           "unknown symbol '" + name + "'" + DidYouMean(name, known_));
  }

  void Add(UnitProblem p) {
    if (p.where.file.empty()) p.where.file = m_.file;
    problems_.push_back(std::move(p));
  }

  const std::vector<LookupTable>& tables() const { return m_.tables; }

 private:
  // Checks a definition on first use (depth first, as the compiler does);
  // its unit is the inferred one.
  Symbol Definition(const std::string& name) {
    if (const auto it = done_.find(name); it != done_.end()) return it->second;
    const EquationText& e = *definitions_.at(name);
    for (size_t i = 0; i < visiting_.size(); ++i) {
      if (visiting_[i] == name) {
        std::string cycle;
        for (size_t j = i; j < visiting_.size(); ++j)
          cycle += visiting_[j] + " -> ";
        throw InputError(e.where.file.empty() ? m_.file : e.where.file,
                         e.where.line, e.where.column,
                         "circular definitions: " + cycle + name);
      }
    }
    visiting_.push_back(name);
    const Symbol s = Check(e, std::nullopt);
    visiting_.pop_back();
    done_[name] = s;
    return s;
  }

  Symbol Check(const EquationText& e, const std::optional<Need>& need) {
    UnitBackend backend(this, e);
    const UnitValue v = backend.Judge(
        ExpressionParser<UnitBackend>(e.expression, e.where, &backend,
                                      &m_.tables, &BuiltinFunctions())
            .Parse(),
        need);
    return Symbol{v.unit, v.constant, v.any};
  }

  const ModelDefinition& m_;
  std::map<std::string, Symbol> symbols_, derivatives_, done_;
  std::map<std::string, const EquationText*> definitions_;
  std::vector<std::string> known_, visiting_;
  std::vector<UnitProblem> problems_;
};

UnitValue UnitBackend::Name(const std::string& name, TextSpan span) {
  const Symbol s = checker_->Resolve(name, e_, span);
  UnitValue v;
  v.span = span;
  v.unit = s.unit;
  v.constant = s.constant;
  v.any = s.any;
  return v;
}

void UnitBackend::Report(TextSpan span,
                         const Quantity* found,
                         const std::string& needed,
                         const std::string& message) {
  UnitProblem p;
  p.where = e_.where;
  p.where.column += static_cast<int>(span.begin);
  p.term = TextOf(span);
  p.found = found ? Text(*found) : "";
  p.needed = needed;
  p.message = message;
  checker_->Add(std::move(p));
}

UnitValue UnitBackend::Judge(const UnitValue& v,
                             const std::optional<Need>& need) {
  if (v.any) return v;
  UnitValue out = v;
  out.terms.clear();
  if (v.terms.empty()) {
    if (need && !Conform(v.unit, need->unit)) {
      Report(v.span, &v.unit, Text(need->unit),
             TextOf(v.span) + " has unit " + Text(v.unit) + ", " +
                 need->subject + " needs " + Text(need->unit));
      out.unit = need->unit;
    }
    return out;
  }
  // The unit the terms should give: the need, else the most common one (the
  // first of equals).
  const Term* reference = nullptr;
  if (!need) {
    int best = 0;
    for (const Term& t : v.terms) {
      int count = 0;
      for (const Term& u : v.terms)
        count += Conform(u.unit * u.factor, t.unit * t.factor);
      if (count > best) {
        best = count;
        reference = &t;
      }
    }
  }
  const Quantity target =
      need ? need->unit : reference->unit * reference->factor;
  for (const Term& t : v.terms) {
    if (Conform(t.unit * t.factor, target)) continue;
    const Quantity needed = target / t.factor;
    const bool there = !t.factor.dimension.IsDimensionless();
    std::string message = TextOf(t.span) + " has unit " + Text(t.unit) + ", ";
    if (need) {
      message += need->subject + " needs " + Text(needed);
    } else {
      message += there ? "the sum needs " + Text(needed)
                       : "the other terms of the sum have " + Text(needed);
    }
    if (there) message += " there";
    Report(t.span, &t.unit, Text(needed), message);
  }
  out.unit = target;
  return out;
}

UnitValue UnitBackend::Sum(const UnitValue& a,
                           const UnitValue& b,
                           TextSpan span) {
  UnitValue v;
  v.span = span;
  for (const UnitValue* x : {&a, &b}) {
    if (x->any) continue;
    if (x->terms.empty()) {
      v.terms.push_back({x->span, x->unit, kNone});
    } else {
      v.terms.insert(v.terms.end(), x->terms.begin(), x->terms.end());
    }
  }
  if (v.terms.empty()) {
    v.any = true;
  } else {
    const Term& first = v.terms.front();
    bool like = true;
    for (const Term& t : v.terms)
      like = like && Conform(t.unit * t.factor, first.unit * first.factor);
    if (like) {
      v.unit = first.unit * first.factor;
      v.terms.clear();
    }
  }
  return v;
}

UnitValue UnitBackend::Product(const UnitValue& a_in,
                               const UnitValue& b_in,
                               bool divide,
                               TextSpan span) {
  // An unlike sum keeps its terms through a factor of one unit (distributed);
  // two unlike sums, or one as a divisor, are judged first.
  const bool keep_a = !a_in.terms.empty() && b_in.terms.empty();
  const bool keep_b = !divide && a_in.terms.empty() && !b_in.terms.empty();
  const UnitValue a = keep_a ? a_in : Judge(a_in, std::nullopt);
  const UnitValue b = keep_b ? b_in : Judge(b_in, std::nullopt);
  UnitValue v;
  v.span = span;
  if (divide && b.constant && *b.constant == 0.0) {
    const std::string divisor = TextOf(b.span);
    const bool literal =
        divisor.find_first_not_of("0.eE+-") == std::string::npos;
    Report(b.span, nullptr, "",
           literal ? "division by zero"
                   : "division by zero: " + divisor + " is 0");
    v.any = true;
    return v;
  }
  if (a.any || b.any) {
    v.any = true;
    return v;
  }
  if (!a.terms.empty()) {
    v.terms = a.terms;
    for (Term& t : v.terms)
      t.factor = divide ? t.factor / b.unit : t.factor * b.unit;
  } else if (!b.terms.empty()) {  // a * (unlike sum)
    v.terms = b.terms;
    for (Term& t : v.terms) t.factor = t.factor * a.unit;
  } else {
    v.unit = divide ? a.unit / b.unit : a.unit * b.unit;
  }
  return v;
}

UnitValue UnitBackend::TwoLike(OpCode op,
                               const UnitValue& a_in,
                               const UnitValue& b_in,
                               TextSpan span) {
  const UnitValue a = Judge(a_in, std::nullopt);
  const UnitValue b = Judge(b_in, std::nullopt);
  const std::string name = op == OpCode::kAtan2 ? "atan2"
                           : op == OpCode::kMin ? "min"
                                                : "max";
  if (!a.any && !b.any && !Conform(a.unit, b.unit)) {
    Report(b.span, &b.unit, Text(a.unit),
           TextOf(b.span) + " has unit " + Text(b.unit) + ", " + name +
               " needs the unit of its first argument, " + Text(a.unit));
  }
  UnitValue v;
  v.span = span;
  if (op == OpCode::kAtan2) {
    v.unit = kRadian;
  } else if (a.any && b.any) {
    v.any = true;
  } else {
    v.unit = a.any ? b.unit : a.unit;
  }
  return v;
}

UnitValue UnitBackend::Binary(OpCode op,
                              const UnitValue& a,
                              const UnitValue& b,
                              TextSpan span) {
  UnitValue v;
  switch (op) {
    case OpCode::kAdd:
    case OpCode::kSub:
      v = Sum(a, b, span);
      break;
    case OpCode::kMul:
    case OpCode::kDiv:
      v = Product(a, b, op == OpCode::kDiv, span);
      break;
    default:  // atan2 min max
      v = TwoLike(op, a, b, span);
      break;
  }
  if (a.constant && b.constant)
    v.constant = FoldConstant(op, *a.constant, *b.constant);
  return v;
}

UnitValue UnitBackend::Unary(OpCode op, const UnitValue& x, TextSpan span) {
  UnitValue v;
  if (op == OpCode::kNeg) {
    v = x;
  } else if (op == OpCode::kSqrt) {
    v = Judge(x, std::nullopt);
    const Dimension& d = v.unit.dimension;
    if (!v.any) {
      if (d.length % 2 || d.mass % 2 || d.time % 2 || d.temperature % 2) {
        Report(x.span, &v.unit, "a unit with even exponents",
               TextOf(x.span) + " has unit " + Text(v.unit) +
                   ", sqrt needs a unit with even exponents");
        v.any = true;
      } else {
        v.unit = {{d.length / 2, d.mass / 2, d.time / 2, d.temperature / 2},
                  v.unit.angle % 2 ? 0 : v.unit.angle / 2};
      }
    }
  } else if (op == OpCode::kAbs) {
    v = Judge(x, std::nullopt);
  } else {
    const bool trig =
        op == OpCode::kSin || op == OpCode::kCos || op == OpCode::kTan;
    std::string name;
    for (const auto& [n, info] : ExpressionFunctions()) {
      if (info.op == op) name = n;
    }
    Judge(x, Need{trig ? kRadian : kNone, "the argument of " + name});
    const bool inverse =
        op == OpCode::kAsin || op == OpCode::kAcos || op == OpCode::kAtan;
    v.unit = inverse ? kRadian : kNone;
  }
  v.span = span;
  v.terms.clear();
  if (op == OpCode::kNeg) v.terms = x.terms;
  v.constant.reset();
  if (x.constant) v.constant = FoldConstant(op, *x.constant, 0.0);
  return v;
}

UnitValue UnitBackend::Power(const UnitValue& base_in,
                             const UnitValue& exponent_in,
                             TextSpan span) {
  const UnitValue base = Judge(base_in, std::nullopt);
  const UnitValue exponent = Judge(exponent_in, Need{kNone, "an exponent"});
  UnitValue v;
  v.span = span;
  if (base.constant && exponent.constant)
    v.constant = std::pow(*base.constant, *exponent.constant);
  if (base.constant && *base.constant == 0.0 && exponent.constant &&
      *exponent.constant < 0.0) {
    Report(base.span, nullptr, "",
           "division by zero: " + TextOf(base.span) +
               " is 0 and the exponent is negative");
    v.any = true;
    return v;
  }
  if (base.any) {
    v.any = true;
    return v;
  }
  if (!exponent.constant) {
    if (!Conform(base.unit, kNone)) {
      Report(base.span, &base.unit, "-",
             TextOf(base.span) + " has unit " + Text(base.unit) +
                 ", a base raised to the non-constant exponent " +
                 TextOf(exponent.span) + " needs -");
    }
    v.unit = kNone;
    return v;
  }
  // Whole multiples of the exponent, or nothing.
  const double e = *exponent.constant;
  auto times = [e](int k, int* out) {
    *out = 0;
    if (k == 0) return true;
    const double r = k * e;
    if (!std::isfinite(r) || std::abs(r) > 1000.0 ||
        std::abs(r - std::round(r)) > 1e-9)
      return false;
    *out = static_cast<int>(std::round(r));
    return true;
  };
  const Dimension& d = base.unit.dimension;
  Dimension result;
  const bool whole =
      times(d.length, &result.length) && times(d.mass, &result.mass) &&
      times(d.time, &result.time) && times(d.temperature, &result.temperature);
  if (!whole) {
    const std::string power = FormatNumber("%g", e);
    Report(base.span, &base.unit,
           "a unit whose exponents times " + power + " are whole numbers",
           TextOf(base.span) + " has unit " + Text(base.unit) + ", the power " +
               power + " needs a unit whose exponents times " + power +
               " are whole numbers");
    v.any = true;
    return v;
  }
  int angle = 0;
  v.unit = {result, times(base.unit.angle, &angle) ? angle : 0};
  return v;
}

UnitValue UnitBackend::Table(int index,
                             const std::vector<UnitValue>& args,
                             TextSpan span) {
  const LookupTable& t = checker_->tables()[static_cast<size_t>(index)];
  auto unit_of = [&](const std::string& text) {
    std::string why;
    const std::optional<Unit> u = ParseUnit(text, &why);
    if (!u) {
      throw InputError(t.where.file, t.where.line, t.where.column,
                       "table " + t.name + ": " + why);
    }
    return Of(*u);
  };
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& bp = i == 0 ? t.x_unit : t.y_unit;
    const std::string which = args.size() == 1 ? "the argument"
                              : i == 0         ? "the 1st argument"
                                               : "the 2nd argument";
    Judge(args[i], Need{unit_of(bp), which + " of table " + t.name +
                                         " (breakpoints in " + bp + ")"});
  }
  UnitValue v;
  v.span = span;
  v.unit = unit_of(t.value_unit);
  const UnitValue& a = args[0];
  const UnitValue& b = args.size() > 1 ? args[1] : args[0];
  if (a.constant && b.constant) v.constant = t(*a.constant, *b.constant);
  return v;
}

// A built-in function by its signature: each argument in its parameter's
// unit, the call in the result's.
UnitValue UnitBackend::Inline(int index,
                              const std::vector<UnitValue>& args,
                              TextSpan span) {
  const InlineFunction& f = BuiltinFunctions()[static_cast<size_t>(index)];
  auto unit_of = [&](const std::string& text) {
    std::string why;
    const std::optional<Unit> u = ParseUnit(text, &why);
    FLIGHTID_CHECK(u.has_value());
    return Of(*u);
  };
  for (size_t i = 0; i < args.size(); ++i) {
    Judge(args[i], Need{unit_of(f.parameter_units[i]),
                        "the argument " + f.parameters[i] + " of " + f.name +
                            " (in " + f.parameter_units[i] + ")"});
  }
  UnitValue v;
  v.span = span;
  v.unit = unit_of(f.result_unit);
  return v;
}

}  // namespace

std::string UnitProblem::ToString() const {
  return FormatLocation(where.file, where.line, where.column) + message;
}

std::vector<UnitProblem> CheckModelUnits(const ModelDefinition& model) {
  return Checker(model).Run();
}

void RequireConsistentUnits(const ModelDefinition& model) {
  const std::vector<UnitProblem> problems = CheckModelUnits(model);
  if (problems.empty()) return;
  const UnitProblem& p = problems.front();
  std::string message = p.message;
  if (problems.size() > 1) {
    message += " (and " + std::to_string(problems.size() - 1) +
               " more unit problem" + (problems.size() > 2 ? "s" : "") + ")";
  }
  throw InputError(p.where.file, p.where.line, p.where.column, message);
}

}  // namespace flightid

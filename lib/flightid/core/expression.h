// Arithmetic expressions as users write them in model files and channel maps:
//   alpha_dot = Z0 + Za*alpha + (1 + Zq)*q + Zde*de
// Grammar (precedence low to high; '^' is right-associative and binds tighter
// than unary minus, so -x^2 = -(x^2)):
//   expression := term (('+' | '-') term)*
//   term       := unary (('*' | '/') unary)*
//   unary      := ('-' | '+') unary | power
//   power      := primary ('^' unary)?
//   primary    := number | name | name '(' expression (',' expression)* ')' |
//   '(' expression ')'
// Functions: sin cos tan asin acos atan atan2 sqrt exp log abs min max, and
// the model's lookup tables (LookupTable) by name.
//
// An expression is parsed once and compiled onto a Tape: a flat list of
// register instructions over a slot array (inputs, constants, temporaries).
// Evaluate<T>() runs the tape with double or ceres::Jet, so the identification
// back-end differentiates user models exactly.
#pragma once

#include <cmath>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace flightid {

enum class OpCode : unsigned char {
  kCopy,
  kNeg,
  kAdd,
  kSub,
  kMul,
  kDiv,
  kPow,
  kSquare,
  kCube,
  kInverse,
  kSin,
  kCos,
  kTan,
  kAsin,
  kAcos,
  kAtan,
  kAtan2,
  kSqrt,
  kExp,
  kLog,
  kAbs,
  kMin,
  kMax,
  kMulAdd,
  kTable,  // dst = tables[c](a) or tables[c](a, b)
  kSinCos  // dst = sin(a) and b = cos(a): b is written, not read (made from a
           // kSin and a kCos of one slot by the compiled model's tape passes)
};

struct Instruction {
  OpCode op;
  int dst, a, b, c;  // slots; kMulAdd: dst = a * b + c; kTable: c is the
                     // table's index, b is -1 for a 1-D table; kSinCos: b is
                     // the second destination
};

// Where an expression came from, for error messages.
struct SourceLocation {
  std::string file;
  int line = 0;
  int column = 0;  // column of the first character of the expression text
};

// A 1-D or 2-D table of a model file, called like a function: linear (1-D) or
// bilinear (2-D) interpolation between breakpoints, held at the end values
// outside them (as JSBSim's tables do). With ceres::Jet arguments the result
// carries the slope of the cell, so tables are differentiated exactly (the
// derivative jumps at breakpoints and is zero outside).
struct LookupTable {
  std::string name;
  std::vector<double> x, y;    // breakpoints, strictly increasing, SI; y
                               // empty for a 1-D table
  std::vector<double> values;  // SI; 2-D: row-major, x.size() rows
  SourceLocation where;
  // The units as declared ("-" where none is written), for the dimensional
  // analysis of model files (flightid/models/unit_check.h).
  std::string x_unit = "-", y_unit = "-", value_unit = "-";
  int arity() const { return y.empty() ? 1 : 2; }

  template <typename T>
  T operator()(const T& a, const T& b) const;

 private:
  // The cell [bp[i], bp[i+1]] holding v (the argument, already clamped).
  template <typename T>
  static size_t Cell(const std::vector<double>& bp, const T& v) {
    size_t lo = 0, hi = bp.size() - 1;
    while (hi - lo > 1) {
      const size_t mid = (lo + hi) / 2;
      if (v < bp[mid]) {
        hi = mid;
      } else {
        lo = mid;
      }
    }
    return lo;
  }
  template <typename T>
  static T Clamp(const std::vector<double>& bp, const T& v) {
    if (v < bp.front()) return T(bp.front());
    if (v > bp.back()) return T(bp.back());
    return v;
  }
};

template <typename T>
T LookupTable::operator()(const T& a_in, const T& b_in) const {
  const T a = Clamp(x, a_in);
  const size_t i = Cell(x, a);
  const T sx = (a - x[i]) / (x[i + 1] - x[i]);
  if (y.empty()) return T(values[i]) + sx * (values[i + 1] - values[i]);
  const T b = Clamp(y, b_in);
  const size_t j = Cell(y, b);
  const T sy = (b - y[j]) / (y[j + 1] - y[j]);
  const size_t n = y.size();
  const double f00 = values[i * n + j], f01 = values[i * n + j + 1],
               f10 = values[(i + 1) * n + j], f11 = values[(i + 1) * n + j + 1];
  return T(f00) + sx * (f10 - f00) + sy * (f01 - f00) +
         sx * sy * (f11 - f10 - f01 + f00);
}

// A function of the expression language defined by an expression of its
// parameters: the built-in functions of model files (flightid/models/
// builtin_functions.h: the 1976 standard atmosphere, the Euler-angle
// kinematics). A call compiles as the body with the argument values bound to
// the parameter names, so ceres::Jet differentiates it as any expression, and
// the dimensional analysis (flightid/models/unit_check.h) checks each argument
// against its declared unit and gives the call the result's unit.
struct InlineFunction {
  std::string name;
  std::vector<std::string> parameters;
  std::vector<std::string> parameter_units;  // unit expressions, one each
  std::string result_unit;
  std::string body;  // refers to the parameters and numbers only
  std::string description;
};

// A compiled program over a caller-owned slot array. Slots [0, num_bound) are
// bound by the caller (states, inputs, parameters, ...), then the program's
// constants, then temporaries.
struct Tape {
  std::vector<Instruction> code;
  std::vector<std::pair<int, double>>
      constants;  // (slot, value), loaded once per slot array
  int num_slots = 0;
  // Instruction indices where sections end (MarkSection); the last entry is
  // code.size().
  std::vector<size_t> section_ends;
  std::vector<LookupTable> tables;  // called by kTable
};

// Parses `text` and compiles it onto `builder`'s tape. `resolve` maps a name to
// its slot, or returns -1 for an unknown name; `known_names` feeds the "did you
// mean" hint. The result is the slot holding the value. Throws InputError at
// the exact column of the fault.
class TapeBuilder {
 public:
  explicit TapeBuilder(int num_bound);
  int Compile(const std::string& text,
              const SourceLocation& where,
              const std::function<int(const std::string&)>& resolve,
              const std::vector<std::string>& known_names);
  // With named constants: `constant(name, &value)` returns true for a name
  // whose value is known at compile time; such names fold like number literals.
  // `*folded` is set when the whole expression reduced to a constant (its value
  // in `*value`).
  int Compile(const std::string& text,
              const SourceLocation& where,
              const std::function<int(const std::string&)>& resolve,
              const std::vector<std::string>& known_names,
              const std::function<bool(const std::string&, double*)>& constant,
              bool* folded,
              double* value);
  // The tables expressions may call by name (kept in the tape).
  void SetTables(std::vector<LookupTable> tables);
  // The inline functions expressions may call by name (expanded at compile
  // time; tables of the same name take precedence).
  void SetFunctions(const std::vector<InlineFunction>* functions) {
    functions_ = functions;
  }
  // Appends dst = src (to place a result in a fixed slot).
  void Copy(int dst, int src);
  // Reserves a new temporary slot.
  int NewSlot();
  // Ends a section: code before this point can be run alone (EvaluateRange).
  void MarkSection();
  Tape Finish();
  int num_slots() const { return next_slot_; }
  // The slot of a constant (one per distinct value), and dst = op(a, b, c)
  // in a new slot: for the backends of the parser and of the recording of C++
  // models (flightid/models/internal/tape_recorder.h).
  int Constant(double value);
  int Emit(OpCode op, int a, int b = -1, int c = -1);

 private:
  friend class TapeBackend;
  Tape tape_;
  const std::vector<InlineFunction>* functions_ = nullptr;
  int next_slot_;
};

// The names an expression refers to (for dependency ordering); throws
// InputError on syntax.
std::vector<std::string> ReferencedNames(const std::string& text,
                                         const SourceLocation& where);

template <typename T>
inline void EvaluateRange(const Tape& tape, size_t begin, size_t end, T* slots);
// With ceres::Jet slots, flightid/models/internal/jet_tape.h has a faster
// overload.

template <typename T>
inline void Evaluate(const Tape& tape, T* slots) {
  EvaluateRange(tape, 0, tape.code.size(), slots);
}

// One instruction of the tape (inlined into the loops that run tapes: as a
// call per instruction it cost the double tape of a nonlinear fit 37 % more
// instructions, callgrind).
template <typename T>
[[gnu::always_inline]] inline void ExecuteInstruction(const Tape& tape,
                                                      const Instruction& i,
                                                      T* slots) {
  using std::abs, std::acos, std::asin, std::atan, std::atan2, std::cos,
      std::exp, std::log, std::pow, std::sin, std::sqrt, std::tan;
  T& d = slots[i.dst];
  const T& a = slots[i.a];
  switch (i.op) {
    case OpCode::kCopy:
      d = a;
      break;
    case OpCode::kNeg:
      d = -a;
      break;
    case OpCode::kAdd:
      d = a + slots[i.b];
      break;
    case OpCode::kSub:
      d = a - slots[i.b];
      break;
    case OpCode::kMul:
      d = a * slots[i.b];
      break;
    case OpCode::kDiv:
      d = a / slots[i.b];
      break;
    case OpCode::kPow:
      d = pow(a, slots[i.b]);
      break;
    case OpCode::kSquare:
      d = a * a;
      break;
    case OpCode::kCube:
      d = a * a * a;
      break;
    case OpCode::kInverse:
      d = T(1.0) / a;
      break;
    case OpCode::kSin:
      d = sin(a);
      break;
    case OpCode::kCos:
      d = cos(a);
      break;
    case OpCode::kTan:
      d = tan(a);
      break;
    case OpCode::kAsin:
      d = asin(a);
      break;
    case OpCode::kAcos:
      d = acos(a);
      break;
    case OpCode::kAtan:
      d = atan(a);
      break;
    case OpCode::kAtan2:
      d = atan2(a, slots[i.b]);
      break;
    case OpCode::kSqrt:
      d = sqrt(a);
      break;
    case OpCode::kExp:
      d = exp(a);
      break;
    case OpCode::kLog:
      d = log(a);
      break;
    case OpCode::kAbs:
      d = abs(a);
      break;
    case OpCode::kMin:
      d = a < slots[i.b] ? a : slots[i.b];
      break;
    case OpCode::kMax:
      d = a > slots[i.b] ? a : slots[i.b];
      break;
    case OpCode::kTable:
      d = tape.tables[static_cast<size_t>(i.c)](a, i.b >= 0 ? slots[i.b] : a);
      break;
    case OpCode::kMulAdd:
      d = a * slots[i.b] + slots[i.c];
      break;
    case OpCode::kSinCos: {
      // d and b are not a (new slots); glibc's sincos, which the compiler
      // makes of the two calls, gives the bits of sin and of cos.
      const T s = sin(a), c = cos(a);
      slots[i.b] = c;
      d = s;
      break;
    }
  }
}

template <typename T>
inline void EvaluateRange(const Tape& tape,
                          size_t begin,
                          size_t end,
                          T* slots) {
  for (size_t k = begin; k < end; ++k)
    ExecuteInstruction(tape, tape.code[k], slots);
}

// Writes the tape's constants into their slots (once per slot array).
template <typename T>
inline void LoadConstants(const Tape& tape, T* slots) {
  for (const auto& [slot, value] : tape.constants) slots[slot] = T(value);
}

}  // namespace flightid

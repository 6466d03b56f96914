// The recording of a C++ model class (flightid/models/native_model.h) onto
// the tape model files compile to (flightid/core/expression.h): the class's
// templated Derivatives and Outputs run once with RecordedScalar, a scalar
// whose arithmetic appends instructions instead of computing (operator
// overloading, as in the tape-based automatic differentiation of ADOL-C;
// Griewank & Walther 2008, ch. 6). Every later evaluation is the tape's, with
// what model files get: the loop-invariant instructions hoisted, Jets in SIMD
// packets, and the transition matrices of affine models.
//
// A tape is one straight-line program, so the recording is refused (the
// class is then evaluated directly, as before) when the class
//  - compares a value that depends on the states, inputs or parameters
//    (`if (alpha > 0.2)`, std::min/std::max, a loop until convergence,
//    isfinite): the branch taken at the recording point would be frozen;
//  - calls a function the tape does not have (sinh, tanh, hypot, floor, ...).
// Comparisons of constants only are allowed (they decide the same way at
// every evaluation). Constant sub-expressions are folded in doubles, as the
// model-file compiler folds them, and the rules of TapeBuilder (x * 1 and
// x + 0 emit nothing, x^2 is a square) are the same, so the same equations
// give the same instructions. The values carried along (the states and inputs
// at zero, the parameters at their values in the definition) only steer the
// recording run itself.
#pragma once

#include <cmath>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

#include "flightid/core/expression.h"

namespace flightid::internal {

class TapeRecording;

// A value during the recording: a constant (no slot yet), or a slot of the
// tape.
class RecordedScalar {
 public:
  RecordedScalar() = default;
  explicit RecordedScalar(double value) : value_(value) {}
  RecordedScalar(TapeRecording* recording, int slot, double value)
      : recording_(recording), slot_(slot), value_(value) {}

  bool is_constant() const { return slot_ < 0; }
  int slot() const { return slot_; }
  double value() const { return value_; }
  TapeRecording* recording() const { return recording_; }

  RecordedScalar& operator+=(const RecordedScalar& b);
  RecordedScalar& operator-=(const RecordedScalar& b);
  RecordedScalar& operator*=(const RecordedScalar& b);
  RecordedScalar& operator/=(const RecordedScalar& b);
  RecordedScalar& operator+=(double b) { return *this += RecordedScalar(b); }
  RecordedScalar& operator-=(double b) { return *this -= RecordedScalar(b); }
  RecordedScalar& operator*=(double b) { return *this *= RecordedScalar(b); }
  RecordedScalar& operator/=(double b) { return *this /= RecordedScalar(b); }

 private:
  TapeRecording* recording_ = nullptr;
  int slot_ = -1;
  double value_ = 0.0;
};

// The tape under construction, and whether it is still valid.
class TapeRecording {
 public:
  // Slots [0, num_bound) are the workspace's bound part (compiled_model.h).
  explicit TapeRecording(int num_bound) : builder_(num_bound) {}

  // The scalar bound to `slot`, with `value` to steer the recording run.
  RecordedScalar Bound(int slot, double value) {
    return RecordedScalar(this, slot, value);
  }
  // op(a, b) (b unused for one-argument operations), at least one of them
  // on the tape.
  RecordedScalar Apply(OpCode op,
                       const RecordedScalar& a,
                       const RecordedScalar& b = RecordedScalar());
  // The slot holding x (a constant gets one).
  int SlotOf(const RecordedScalar& x);
  void MarkSection() { builder_.MarkSection(); }
  Tape Finish() { return builder_.Finish(); }

  // Refuses the recording, for `why` (the first reason is kept).
  void Refuse(const std::string& why) {
    if (why_refused_.empty()) why_refused_ = why;
  }
  bool refused() const { return !why_refused_.empty(); }
  const std::string& why_refused() const { return why_refused_; }

 private:
  TapeBuilder builder_;
  std::string why_refused_;
};

// The recording a value belongs to (null for constants).
inline TapeRecording* RecordingOf(const RecordedScalar& a,
                                  const RecordedScalar& b) {
  return a.recording() ? a.recording() : b.recording();
}

// op(a, b): folded when both are constants, else recorded.
RecordedScalar Record(OpCode op,
                      const RecordedScalar& a,
                      const RecordedScalar& b = RecordedScalar());

// A comparison: allowed between constants, else it refuses the recording.
inline bool Compared(const RecordedScalar& a,
                     const RecordedScalar& b,
                     bool result) {
  if (TapeRecording* r = RecordingOf(a, b))
    r->Refuse(
        "it compares a value that depends on the states, inputs or "
        "parameters (a branch, std::min/std::max, isfinite)");
  return result;
}

// A function the tape has no instruction for: refuses the recording.
inline RecordedScalar Unsupported(const char* name,
                                  const RecordedScalar& a,
                                  double value) {
  if (a.recording())
    a.recording()->Refuse(std::string("it calls ") + name +
                          ", which the tape has no instruction for");
  return RecordedScalar(value);
}

using R = RecordedScalar;

inline R operator+(const R& a) { return a; }
inline R operator-(const R& a) { return Record(OpCode::kNeg, a); }

#define FLIGHTID_RECORDED_BINARY(symbol, op)         \
  inline R operator symbol(const R& a, const R& b) { \
    return Record(op, a, b);                         \
  }                                                  \
  inline R operator symbol(const R& a, double b) {   \
    return Record(op, a, R(b));                      \
  }                                                  \
  inline R operator symbol(double a, const R& b) {   \
    return Record(op, R(a), b);                      \
  }                                                  \
  inline R& R::operator symbol##=(const R& b) { return *this = *this symbol b; }
FLIGHTID_RECORDED_BINARY(+, OpCode::kAdd)
FLIGHTID_RECORDED_BINARY(-, OpCode::kSub)
FLIGHTID_RECORDED_BINARY(*, OpCode::kMul)
FLIGHTID_RECORDED_BINARY(/, OpCode::kDiv)
#undef FLIGHTID_RECORDED_BINARY

#define FLIGHTID_RECORDED_COMPARISON(symbol)            \
  inline bool operator symbol(const R& a, const R& b) { \
    return Compared(a, b, a.value() symbol b.value());  \
  }                                                     \
  inline bool operator symbol(const R& a, double b) {   \
    return Compared(a, R(b), a.value() symbol b);       \
  }                                                     \
  inline bool operator symbol(double a, const R& b) {   \
    return Compared(R(a), b, a symbol b.value());       \
  }
FLIGHTID_RECORDED_COMPARISON(<)
FLIGHTID_RECORDED_COMPARISON(<=)
FLIGHTID_RECORDED_COMPARISON(>)
FLIGHTID_RECORDED_COMPARISON(>=)
FLIGHTID_RECORDED_COMPARISON(==)
FLIGHTID_RECORDED_COMPARISON(!=)
#undef FLIGHTID_RECORDED_COMPARISON

// The functions of the expression language (the tape's instructions).
#define FLIGHTID_RECORDED_UNARY(name, op) \
  inline R name(const R& a) { return Record(op, a); }
FLIGHTID_RECORDED_UNARY(sin, OpCode::kSin)
FLIGHTID_RECORDED_UNARY(cos, OpCode::kCos)
FLIGHTID_RECORDED_UNARY(tan, OpCode::kTan)
FLIGHTID_RECORDED_UNARY(asin, OpCode::kAsin)
FLIGHTID_RECORDED_UNARY(acos, OpCode::kAcos)
FLIGHTID_RECORDED_UNARY(atan, OpCode::kAtan)
FLIGHTID_RECORDED_UNARY(sqrt, OpCode::kSqrt)
FLIGHTID_RECORDED_UNARY(exp, OpCode::kExp)
FLIGHTID_RECORDED_UNARY(log, OpCode::kLog)
FLIGHTID_RECORDED_UNARY(abs, OpCode::kAbs)
FLIGHTID_RECORDED_UNARY(fabs, OpCode::kAbs)
#undef FLIGHTID_RECORDED_UNARY
inline R atan2(const R& y, const R& x) { return Record(OpCode::kAtan2, y, x); }
// ceres::fmin(f, g) is g < f ? g : f (for numbers), the tape's min(g, f).
inline R fmin(const R& f, const R& g) { return Record(OpCode::kMin, g, f); }
inline R fmax(const R& f, const R& g) { return Record(OpCode::kMax, g, f); }
// A power with a constant exponent as the model-file compiler writes it.
R pow(const R& base, const R& exponent);
inline R pow(const R& base, double exponent) { return pow(base, R(exponent)); }
inline R pow(double base, const R& exponent) { return pow(R(base), exponent); }

#define FLIGHTID_RECORDED_UNSUPPORTED(name)             \
  inline R name(const R& a) {                           \
    return Unsupported(#name, a, std::name(a.value())); \
  }
FLIGHTID_RECORDED_UNSUPPORTED(sinh)
FLIGHTID_RECORDED_UNSUPPORTED(cosh)
FLIGHTID_RECORDED_UNSUPPORTED(tanh)
FLIGHTID_RECORDED_UNSUPPORTED(log10)
FLIGHTID_RECORDED_UNSUPPORTED(log1p)
FLIGHTID_RECORDED_UNSUPPORTED(log2)
FLIGHTID_RECORDED_UNSUPPORTED(expm1)
FLIGHTID_RECORDED_UNSUPPORTED(exp2)
FLIGHTID_RECORDED_UNSUPPORTED(cbrt)
FLIGHTID_RECORDED_UNSUPPORTED(floor)
FLIGHTID_RECORDED_UNSUPPORTED(ceil)
FLIGHTID_RECORDED_UNSUPPORTED(erf)
FLIGHTID_RECORDED_UNSUPPORTED(erfc)
#undef FLIGHTID_RECORDED_UNSUPPORTED
inline R hypot(const R& a, const R& b) {
  return Unsupported("hypot", a.recording() ? a : b,
                     std::hypot(a.value(), b.value()));
}

// Tests of the value are comparisons.
inline bool isfinite(const R& a) {
  return Compared(a, a, std::isfinite(a.value()));
}
inline bool isnan(const R& a) { return Compared(a, a, std::isnan(a.value())); }
inline bool isinf(const R& a) { return Compared(a, a, std::isinf(a.value())); }
inline bool IsFinite(const R& a) { return isfinite(a); }
inline bool IsNaN(const R& a) { return isnan(a); }
inline bool IsInfinite(const R& a) { return isinf(a); }

// What a recording gives a CompiledModel: the tape in two sections (the
// derivatives, then the outputs) and the slots of x' and y.
struct RecordedModel {
  Tape tape;
  std::vector<int> derivative_slots, output_slots;
};

// A class opts out of the recording (it is then evaluated directly) with
//   static constexpr bool kRecordOnTape = false;
// for a class that does not compile with RecordedScalar (one that reads a
// Jet's members, say).
template <typename Model, typename = void>
struct RecordsOnTape : std::true_type {};
template <typename Model>
struct RecordsOnTape<Model, std::void_t<decltype(Model::kRecordOnTape)>>
    : std::bool_constant<Model::kRecordOnTape> {};

// Records model.Derivatives, then model.Outputs, with the states in slots
// [0, n), the inputs in [n, n + m) and the parameters in
// [n + m, n + m + parameters.size()), the temporaries from slot `num_bound`
// on. nullopt when the recording is refused (see the top of this file), the
// reason in *why.
template <typename Model>
std::optional<RecordedModel> RecordModel(const Model& model,
                                         int n,
                                         int m,
                                         const std::vector<double>& parameters,
                                         int num_outputs,
                                         int num_bound,
                                         std::string* why) {
  TapeRecording recording(num_bound);
  std::vector<RecordedScalar> x, u, p, xdot(static_cast<size_t>(n)),
      y(static_cast<size_t>(num_outputs));
  for (int i = 0; i < n; ++i) x.push_back(recording.Bound(i, 0.0));
  for (int i = 0; i < m; ++i) u.push_back(recording.Bound(n + i, 0.0));
  for (size_t i = 0; i < parameters.size(); ++i) {
    p.push_back(recording.Bound(n + m + static_cast<int>(i), parameters[i]));
  }
  model.Derivatives(x.data(), u.data(), p.data(), xdot.data());
  recording.MarkSection();
  model.Outputs(x.data(), u.data(), p.data(), xdot.data(), y.data());
  if (recording.refused()) {
    *why = recording.why_refused();
    return std::nullopt;
  }
  RecordedModel recorded;
  for (const auto& v : xdot)
    recorded.derivative_slots.push_back(recording.SlotOf(v));
  for (const auto& v : y) recorded.output_slots.push_back(recording.SlotOf(v));
  recorded.tape = recording.Finish();
  return recorded;
}

}  // namespace flightid::internal

#include "flightid/models/internal/tape_recorder.h"

#include "flightid/core/expression_parser.h"

namespace flightid::internal {

namespace {

bool IsBinary(OpCode op) {
  switch (op) {
    case OpCode::kAdd:
    case OpCode::kSub:
    case OpCode::kMul:
    case OpCode::kDiv:
    case OpCode::kPow:
    case OpCode::kAtan2:
    case OpCode::kMin:
    case OpCode::kMax:
      return true;
    default:
      return false;
  }
}

}  // namespace

RecordedScalar Record(OpCode op,
                      const RecordedScalar& a,
                      const RecordedScalar& b) {
  TapeRecording* r = RecordingOf(a, b);
  if (!r) return RecordedScalar(FoldConstant(op, a.value(), b.value()));
  return r->Apply(op, a, b);
}

int TapeRecording::SlotOf(const RecordedScalar& x) {
  return x.is_constant() ? builder_.Constant(x.value()) : x.slot();
}

RecordedScalar TapeRecording::Apply(OpCode op,
                                    const RecordedScalar& a,
                                    const RecordedScalar& b) {
  const double value = FoldConstant(op, a.value(), b.value());
  const bool binary = IsBinary(op);
  // The identities the model-file compiler applies (expression.cc,
  // TapeBackend::Binary): x * 1, x / 1, 1 * x, x + 0, x - 0, 0 + x emit
  // nothing. They are exact for doubles and Jets.
  if (binary) {
    const bool mul_div = op == OpCode::kMul || op == OpCode::kDiv;
    const bool add_sub = op == OpCode::kAdd || op == OpCode::kSub;
    if (b.is_constant() &&
        ((mul_div && b.value() == 1.0) || (add_sub && b.value() == 0.0)))
      return a;
    if (a.is_constant() && ((op == OpCode::kMul && a.value() == 1.0) ||
                            (op == OpCode::kAdd && a.value() == 0.0)))
      return b;
    // x * x is the square the compiler writes for x^2: the same value, and
    // with Jets 2 x x' exactly as Ceres' x * x (jet_tape.h).
    if (op == OpCode::kMul && !a.is_constant() && a.slot() == b.slot())
      return RecordedScalar(this, builder_.Emit(OpCode::kSquare, a.slot()),
                            value);
  }
  const int sa = SlotOf(a);
  const int sb = binary ? SlotOf(b) : -1;
  return RecordedScalar(this, builder_.Emit(op, sa, sb), value);
}

RecordedScalar pow(const RecordedScalar& base, const RecordedScalar& exponent) {
  // The model-file compiler's powers (expression.cc, TapeBackend::Power).
  if (exponent.is_constant() && !base.is_constant()) {
    const double e = exponent.value();
    if (e == 2.0) return Record(OpCode::kSquare, base);
    if (e == 3.0) return Record(OpCode::kCube, base);
    if (e == 1.0) return base;
    if (e == -1.0) return Record(OpCode::kInverse, base);
    if (e == 0.5) return Record(OpCode::kSqrt, base);
  }
  return Record(OpCode::kPow, base, exponent);
}

}  // namespace flightid::internal

// The Jet tape (flightid/models/internal/jet_tape.h) writes its arithmetic into
// the destination slot instead of through Ceres' operators. Every operation it
// rewrites must give the operators' result to the last bit, also when the
// destination is one of the operands, and for Jet widths that are and are not
// a multiple of the SIMD packet (the tail loop).
#include "flightid/models/internal/jet_tape.h"

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

namespace flightid {
namespace {

template <int N>
ceres::Jet<double, N> Seed(double value, double step) {
  ceres::Jet<double, N> j(value);
  for (int i = 0; i < N; ++i) j.v[i] = step * (i + 1) - 0.37 * i * i;
  return j;
}

template <int N>
bool SameBits(const ceres::Jet<double, N>& x, const ceres::Jet<double, N>& y) {
  return std::memcmp(&x.a, &y.a, sizeof(double)) == 0 &&
         std::memcmp(x.v.data(), y.v.data(), N * sizeof(double)) == 0;
}

template <int N>
void CheckEveryOperation() {
  const OpCode ops[] = {OpCode::kNeg, OpCode::kAdd,    OpCode::kSub,
                        OpCode::kMul, OpCode::kMulAdd, OpCode::kSquare,
                        OpCode::kSin, OpCode::kCos,    OpCode::kDiv};
  // dst: a new slot (3), or the first or second operand (aliasing).
  for (OpCode op : ops) {
    for (int dst : {3, 0, 1}) {
      Tape tape;
      tape.code.push_back({op, dst, 0, 1, 2});
      tape.num_slots = 4;
      std::vector<ceres::Jet<double, N>> fast = {
          Seed<N>(0.7, 0.3), Seed<N>(-1.3, 1.1), Seed<N>(2.5, -0.6),
          ceres::Jet<double, N>(0.0)};
      std::vector<ceres::Jet<double, N>> generic = fast;
      EvaluateRange(tape, 0, 1, fast.data());  // the Jet overload
      ExecuteInstruction(tape, tape.code[0], generic.data());  // operators
      EXPECT_TRUE(SameBits(fast[static_cast<size_t>(dst)],
                           generic[static_cast<size_t>(dst)]))
          << "op " << static_cast<int>(op) << ", destination slot " << dst
          << ", N = " << N;
    }
  }
}

TEST(JetTape, EqualsTheOperatorsBitForBit) {
  CheckEveryOperation<1>();
  CheckEveryOperation<6>();
  CheckEveryOperation<10>();
  CheckEveryOperation<12>();
}

// kSinCos (the compiled model's sine and cosine of one slot) writes two
// slots: those of Ceres' sin and cos of the Jet, and of std::sin and std::cos
// on doubles (the generic tape).
template <int N>
void CheckSineCosine() {
  Tape tape;
  tape.code.push_back({OpCode::kSinCos, 1, 0, 2, -1});
  tape.num_slots = 3;
  for (double x : {0.7, -1.3, 2.5, 1e-9, 123.456}) {
    std::vector<ceres::Jet<double, N>> jets(3, ceres::Jet<double, N>(0.0));
    jets[0] = Seed<N>(x, 0.3);
    EvaluateRange(tape, 0, 1, jets.data());
    EXPECT_TRUE(SameBits(jets[1], sin(jets[0])))
        << "x = " << x << ", N = " << N;
    EXPECT_TRUE(SameBits(jets[2], cos(jets[0])))
        << "x = " << x << ", N = " << N;
    std::vector<double> values = {x, 0.0, 0.0};
    EvaluateRange(tape, 0, 1, values.data());
    // Each from its own call: the compiler pairs sin(x) and cos(x) of one
    // value into a sincos, and the cosine's argument passes through a
    // volatile so that they stay two calls here.
    volatile double x_again = x;
    const double s = std::sin(x), c = std::cos(x_again);
    EXPECT_EQ(std::memcmp(&values[1], &s, sizeof(double)), 0) << x;
    EXPECT_EQ(std::memcmp(&values[2], &c, sizeof(double)), 0) << x;
  }
}

TEST(JetTape, SineCosineEqualsSinAndCosBitForBit) {
  CheckSineCosine<1>();
  CheckSineCosine<6>();
  CheckSineCosine<12>();
}

}  // namespace
}  // namespace flightid

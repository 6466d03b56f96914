// The recording of C++ model classes onto the tape
// (flightid/models/internal/tape_recorder.h): which classes are recorded,
// which are refused and why, and that a refused class still evaluates
// directly.
#include "flightid/models/internal/tape_recorder.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "flightid/io/model_file.h"
#include "flightid/models/compiled_model.h"
#include "flightid/models/native_model.h"
#include "longitudinal_point_mass.h"
#include "short_period.h"
#include "test_util.h"

namespace flightid {
namespace {

using examples::ShortPeriod;

ModelDefinition ShortPeriodDefinition() {
  return io::ReadModelFile(
      testing::SourcePath("datasets/models/short_period_bias.yaml"));
}

template <typename Model>
CompiledModel Native(Model model) {
  return CompiledModel(ShortPeriodDefinition(),
                       MakeNativeDynamics(std::move(model)));
}

TEST(TapeRecorder, RecordsTheShortPeriodAsItsModelFile) {
  const CompiledModel file(ShortPeriodDefinition());
  const CompiledModel native = Native(ShortPeriod{});
  EXPECT_TRUE(native.is_native());
  ASSERT_TRUE(native.has_tape()) << native.why_no_tape();
  EXPECT_TRUE(native.is_affine());
  // The same instructions as the compiled file: (1 + Zq) hoisted, then one
  // multiply-add per term.
  EXPECT_EQ(native.num_instructions(), file.num_instructions());
  EXPECT_EQ(native.num_invariant_instructions(),
            file.num_invariant_instructions());
}

TEST(TapeRecorder, RecordsTheNonlinearPointMass) {
  const ModelDefinition d = io::ReadModelFile(
      testing::SourcePath("datasets/models/longitudinal_point_mass.yaml"));
  const CompiledModel file(d);
  const CompiledModel native(
      d, MakeNativeDynamics(examples::LongitudinalPointMass{}));
  ASSERT_TRUE(native.has_tape()) << native.why_no_tape();
  EXPECT_FALSE(native.is_affine());
  // The definitions the class computes again in Outputs (qbar, CD, CL)
  // repeat instructions of the dynamics and are removed, as are the
  // sub-expressions the equations repeat (V / V0, alpha + sigmaT, m V), from
  // the file's tape too: the same number of instructions.
  EXPECT_EQ(native.num_instructions(), file.num_instructions());
}

// x' of the short period with a dead zone on the elevator: a branch on u.
struct Branching : ShortPeriod {
  template <typename T>
  void Derivatives(const T* x, const T* u, const T* p, T* xdot) const {
    ShortPeriod::Derivatives(x, u, p, xdot);
    if (u[0] > 0.01) xdot[1] = xdot[1] + p[7];
  }
};
// std::min compares its arguments.
struct Clamped : ShortPeriod {
  template <typename T>
  void Derivatives(const T* x, const T* u, const T* p, T* xdot) const {
    ShortPeriod::Derivatives(x, u, p, xdot);
    xdot[0] = std::min(xdot[0], T(1.0));
  }
};
// tanh has no instruction on the tape.
struct Saturated : ShortPeriod {
  template <typename T>
  void Derivatives(const T* x, const T* u, const T* p, T* xdot) const {
    using std::tanh;
    ShortPeriod::Derivatives(x, u, p, xdot);
    xdot[1] = tanh(xdot[1]);
  }
};
// Opted out: evaluated directly.
template <typename Model>
struct Direct : Model {
  static constexpr bool kRecordOnTape = false;
};

template <typename Model>
void ExpectRefused(const Model& model, const std::string& reason) {
  const CompiledModel native = Native(model);
  EXPECT_TRUE(native.is_native());
  EXPECT_FALSE(native.has_tape());
  EXPECT_FALSE(native.is_affine());
  EXPECT_NE(native.why_no_tape().find(reason), std::string::npos)
      << native.why_no_tape();
  // Evaluated directly: the class's own double arithmetic, to the bit.
  const double x[2] = {0.03, -0.02}, u[1] = {0.05};
  double p[8];
  for (int i = 0; i < 8; ++i) p[i] = 0.1 * (i + 1);
  std::vector<double> w(static_cast<size_t>(native.workspace_size()));
  native.InitializeWorkspace(w.data());
  double xdot[2], expected[2];
  native.Derivatives(x, u, p, w.data(), xdot);
  model.Derivatives(x, u, p, expected);
  EXPECT_EQ(xdot[0], expected[0]);
  EXPECT_EQ(xdot[1], expected[1]);
}

TEST(TapeRecorder, RefusesBranchesOnTheData) {
  ExpectRefused(Branching{}, "compares a value");
  ExpectRefused(Clamped{}, "compares a value");
}

TEST(TapeRecorder, RefusesFunctionsTheTapeLacks) {
  ExpectRefused(Saturated{}, "tanh");
}

TEST(TapeRecorder, HonoursTheOptOut) {
  ExpectRefused(Direct<ShortPeriod>{}, "opts out");
}

// Comparisons of constants decide the same way at every evaluation: allowed.
struct ConstantBranch : ShortPeriod {
  double gain = 2.0;
  template <typename T>
  void Derivatives(const T* x, const T* u, const T* p, T* xdot) const {
    ShortPeriod::Derivatives(x, u, p, xdot);
    const T k(gain);
    if (k > 1.0) xdot[1] = xdot[1] * k;
  }
};

TEST(TapeRecorder, AllowsComparisonsOfConstants) {
  const CompiledModel native = Native(ConstantBranch{});
  ASSERT_TRUE(native.has_tape()) << native.why_no_tape();
  EXPECT_TRUE(native.is_affine());
}

TEST(TapeRecorder, FoldsConstantsAndKeepsTheCompilerRules) {
  internal::TapeRecording r(2);
  const internal::RecordedScalar x = r.Bound(0, 3.0), c(2.0);
  // Constants fold in doubles, x * 1 and x + 0 are x, x * x a square.
  const internal::RecordedScalar folded = c * c + 1.0;
  EXPECT_TRUE(folded.is_constant());
  EXPECT_EQ(folded.value(), 5.0);
  EXPECT_EQ((x * 1.0).slot(), x.slot());
  EXPECT_EQ((0.0 + x).slot(), x.slot());
  const internal::RecordedScalar square = x * x, cube = pow(x, 3.0);
  const Tape tape = r.Finish();
  ASSERT_EQ(tape.code.size(), 2u);
  EXPECT_EQ(tape.code[0].op, OpCode::kSquare);
  EXPECT_EQ(tape.code[1].op, OpCode::kCube);
  EXPECT_EQ(square.value(), 9.0);
  EXPECT_EQ(cube.value(), 27.0);
  EXPECT_FALSE(r.refused());
}

// The two operations the tape writes differently from Ceres' operators: a
// constant divided by a Jet (the tape's Jet quotient multiplies by 1 / g,
// Ceres' s / g divides) and a constant power (x^2 is the tape's square,
// Ceres' pow(x, 2.0) calls pow).
struct Rational : ShortPeriod {
  template <typename T>
  void Derivatives(const T* x, const T* u, const T* p, T* xdot) const {
    using std::pow;
    xdot[0] = 3.0 / (1.0 + x[0] + p[0] * u[0]) + p[1] * pow(x[1], 2.0);
    xdot[1] = 2.0 / (p[2] + x[1]);
  }
};

// The recorded tape against the class evaluated directly, with Jets. Each
// rewritten operation differs by a few roundings of its result (s * (1 / g)
// rounds twice where s / g rounds once, the derivative -s g' / g^2 three times
// against four; pow and the square are within an ulp): relative 2^-50 per
// term bounds it, and the terms here are positive (no cancellation), so 8 eps
// of the value bounds each sum. With doubles the tape divides as the class
// does, and the square is exact where pow(x, 2) is correctly rounded: the
// same to an ulp.
TEST(TapeRecorder, RewrittenOperationsAgreeToRounding) {
  const CompiledModel recorded = Native(Rational{});
  const CompiledModel direct = Native(Direct<Rational>{});
  ASSERT_TRUE(recorded.has_tape()) << recorded.why_no_tape();
  using J = ceres::Jet<double, 4>;
  std::vector<J> wr(static_cast<size_t>(recorded.workspace_size())),
      wd(static_cast<size_t>(direct.workspace_size()));
  recorded.InitializeWorkspace(wr.data());
  direct.InitializeWorkspace(wd.data());
  const double eps = std::numeric_limits<double>::epsilon();
  for (int trial = 0; trial < 10; ++trial) {
    const double s = 0.1 * trial;
    const J x[2] = {J(0.3 * s, 0), J(0.1 + 0.2 * s, 1)}, u[1] = {J(0.5 * s, 2)};
    std::vector<J> p(8, J(0.1, 3));
    for (int i = 0; i < 8; ++i) p[static_cast<size_t>(i)].a = 0.2 + 0.1 * i;
    J a[2], b[2];
    recorded.Derivatives(x, u, p.data(), wr.data(), a);
    direct.Derivatives(x, u, p.data(), wd.data(), b);
    for (int i = 0; i < 2; ++i) {
      EXPECT_NEAR(a[i].a, b[i].a, 8 * eps * std::abs(b[i].a));
      for (int k = 0; k < 4; ++k)
        EXPECT_NEAR(a[i].v[k], b[i].v[k], 8 * eps * std::abs(b[i].v[k]))
            << "state " << i << ", derivative " << k;
    }
  }
}

}  // namespace
}  // namespace flightid

#include "flightid/core/expression.h"

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "flightid/core/error.h"

namespace flightid {
namespace {

// Compiles `text` over the variables x, y, z (slots 0..2) and evaluates it.
template <typename T>
T Eval(const std::string& text,
       T x,
       T y = T(0.0),
       T z = T(0.0),
       Tape* out_tape = nullptr) {
  const std::vector<std::string> names = {"x", "y", "z"};
  TapeBuilder b(3);
  const int result = b.Compile(
      text, {"f.yaml", 7, 10},
      [&](const std::string& n) {
        for (int i = 0; i < 3; ++i) {
          if (names[static_cast<size_t>(i)] == n) return i;
        }
        return -1;
      },
      names);
  const Tape tape = b.Finish();
  std::vector<T> slots(static_cast<size_t>(tape.num_slots), T(0.0));
  slots[0] = x, slots[1] = y, slots[2] = z;
  LoadConstants(tape, slots.data());
  Evaluate(tape, slots.data());
  if (out_tape) *out_tape = tape;
  return slots[static_cast<size_t>(result)];
}

std::string ErrorOf(const std::string& text) {
  try {
    Eval<double>(text, 1.0);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Expression, PrecedenceAndAssociativity) {
  EXPECT_DOUBLE_EQ(Eval("1 + 2*3", 0.0), 7.0);
  EXPECT_DOUBLE_EQ(Eval("(1 + 2)*3", 0.0), 9.0);
  EXPECT_DOUBLE_EQ(Eval("2^3^2", 0.0), 512.0);  // right-associative
  EXPECT_DOUBLE_EQ(Eval("-x^2", 3.0),
                   -9.0);  // ^ binds tighter than unary minus
  EXPECT_DOUBLE_EQ(Eval("8/4/2", 0.0), 1.0);  // left-associative
  EXPECT_DOUBLE_EQ(Eval("x - y - z", 10.0, 3.0, 2.0), 5.0);
  EXPECT_DOUBLE_EQ(Eval("1.5e-3*x", 2.0), 3e-3);
  EXPECT_DOUBLE_EQ(Eval("--x", 2.0), 2.0);
  EXPECT_DOUBLE_EQ(Eval("x^-1", 4.0), 0.25);
}

TEST(Expression, FunctionsAgreeWithTheStandardLibrary) {
  const double x = 0.3, y = -1.7;
  EXPECT_DOUBLE_EQ(Eval("sin(x) + cos(y)", x, y), std::sin(x) + std::cos(y));
  EXPECT_DOUBLE_EQ(Eval("atan2(y, x)", x, y), std::atan2(y, x));
  EXPECT_DOUBLE_EQ(Eval("sqrt(abs(y))*exp(x) - log(2)", x, y),
                   std::sqrt(1.7) * std::exp(x) - std::log(2.0));
  EXPECT_DOUBLE_EQ(Eval("min(x, y) + max(x, y)", x, y), x + y);
  EXPECT_DOUBLE_EQ(Eval("tan(x) + asin(x) + acos(x) + atan(x)", x),
                   std::tan(x) + std::asin(x) + std::acos(x) + std::atan(x));
}

TEST(Expression, ConstantsAreFoldedAndMultiplyAddIsFused) {
  Tape tape;
  EXPECT_DOUBLE_EQ(Eval("0.5*1.225*2^2*x", 3.0, 0.0, 0.0, &tape),
                   0.5 * 1.225 * 4.0 * 3.0);
  EXPECT_EQ(tape.code.size(),
            1u);  // one multiply: the constant factor is folded
  EXPECT_DOUBLE_EQ(Eval("x*y + z", 2.0, 3.0, 4.0, &tape), 10.0);
  ASSERT_EQ(tape.code.size(), 1u);
  EXPECT_EQ(tape.code[0].op, OpCode::kMulAdd);
}

// The tape differentiates exactly: compare Jet derivatives with hand-derived
// ones.
TEST(Expression, JetDerivativesAreExact) {
  using J = ceres::Jet<double, 2>;
  const double x = 0.7, y = 1.3;
  const J r = Eval<J>("x^2*sin(y) + exp(x*y)/y", J(x, 0), J(y, 1));
  EXPECT_NEAR(r.a, x * x * std::sin(y) + std::exp(x * y) / y, 1e-14);
  EXPECT_NEAR(r.v[0], 2 * x * std::sin(y) + std::exp(x * y), 1e-13);
  EXPECT_NEAR(r.v[1],
              x * x * std::cos(y) + std::exp(x * y) * (x * y - 1) / (y * y),
              1e-13);
}

TEST(Expression, ErrorsNameTheColumn) {
  // The expression starts at column 10 of line 7.
  EXPECT_EQ(ErrorOf("x + Mqq"), "f.yaml:7:14: unknown symbol 'Mqq'");
  EXPECT_EQ(ErrorOf("x + xx"),
            "f.yaml:7:14: unknown symbol 'xx' (did you mean 'x'?)");
  EXPECT_EQ(ErrorOf("x +"),
            "f.yaml:7:13: expected a number, a name or '(' at the end");
  EXPECT_EQ(ErrorOf("(x + 1"), "f.yaml:7:10: unbalanced '(': no matching ')'");
  EXPECT_EQ(ErrorOf("sine(x)"),
            "f.yaml:7:10: unknown function 'sine' (did you mean 'sin'?)");
  EXPECT_EQ(ErrorOf("atan2(x)"), "f.yaml:7:10: atan2 takes 2 arguments, got 1");
  EXPECT_EQ(ErrorOf("x $ 2"),
            "f.yaml:7:12: unexpected '$' (expected an operator or the end)");
  EXPECT_EQ(ErrorOf(""), "f.yaml:7:10: empty expression");
  EXPECT_EQ(ErrorOf("1.2.3"), "f.yaml:7:10: malformed number '1.2.3'");
}

// A hostile file must not exhaust the stack: nesting beyond 200 levels is
// refused at its column.
TEST(Expression, DeepNestingIsRefused) {
  EXPECT_DOUBLE_EQ(
      Eval(std::string(150, '(') + "x" + std::string(150, ')'), 2.0), 2.0);
  EXPECT_NE(ErrorOf(std::string(100000, '(') + "x" + std::string(100000, ')'))
                .find("nested more than 200 levels deep"),
            std::string::npos);
  EXPECT_NE(ErrorOf(std::string(100000, '-') + "x")
                .find("nested more than 200 levels deep"),
            std::string::npos);
}

TEST(Expression, DivisionByZeroAtEvaluationIsNotFiniteNotACrash) {
  EXPECT_TRUE(std::isinf(Eval("1/x", 0.0)));
  EXPECT_TRUE(std::isnan(Eval("sqrt(x)", -1.0)));
}

TEST(Expression, ReferencedNames) {
  const auto names = ReferencedNames("qbar*S*(CL0 + CLa*alpha)", {});
  EXPECT_EQ(names,
            (std::vector<std::string>{"qbar", "S", "CL0", "CLa", "alpha"}));
}

}  // namespace
}  // namespace flightid

#include "flightid/models/compiled_model.h"

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "flightid/core/error.h"
#include "flightid/io/model_file.h"

namespace flightid {
namespace {

CompiledModel Compile(const std::string& yaml) {
  return CompiledModel(io::ParseModelFile(yaml, "m.yaml"));
}

std::string ErrorOf(const std::string& yaml) {
  try {
    Compile(yaml);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

const char* kPointMass = R"(states: {V: m/s, gamma: rad}
inputs: {T: N}
parameters:
  CD0: {value: 0.03}
  CL: {value: 0.5}
constants:
  m: {value: 1000, unit: kg}
  S: {value: 16, unit: m^2}
  rho: {value: 1.225, unit: kg/m^3}
  g: {value: 9.80665, unit: m/s^2}
definitions:
  - D = qbar*S*CD
  - CD = CD0 + 0.05*CL^2
  - qbar = 0.5*rho*V^2
equations:
  - V_dot = (T - D)/m - g*sin(gamma)
  - gamma_dot = (qbar*S*CL/m - g*cos(gamma))/V
outputs:
  V: m/s
  ax: {unit: m/s^2, equation: V_dot + g*sin(gamma)}
)";

TEST(CompiledModel, DefinitionsInDependencyOrderAndDerivativesInOutputs) {
  const CompiledModel model = Compile(kPointMass);
  std::vector<double> w(static_cast<size_t>(model.workspace_size()));
  model.InitializeWorkspace(w.data());
  const double x[] = {50.0, 0.05}, u[] = {2000.0}, p[] = {0.03, 0.5};
  double xdot[2], y[2];
  model.Derivatives(x, u, p, w.data(), xdot);
  const double qbar = 0.5 * 1.225 * 2500, D = qbar * 16 * (0.03 + 0.05 * 0.25);
  EXPECT_NEAR(xdot[0], (2000 - D) / 1000 - 9.80665 * std::sin(0.05), 1e-12);
  EXPECT_NEAR(xdot[1], (qbar * 16 * 0.5 / 1000 - 9.80665 * std::cos(0.05)) / 50,
              1e-12);
  model.Outputs(x, u, p, w.data(), y);
  EXPECT_DOUBLE_EQ(y[0], 50.0);
  EXPECT_NEAR(y[1], (2000 - D) / 1000,
              1e-12);  // the specific force along the path
}

// A model file's repeated sub-expressions are computed once, and the sine
// and cosine of one angle by one sincos (compiled_model.cc): the tape holds
// x + 0.1, its sine-cosine and one multiply-add in the dynamics, the
// sine-cosine of x and two products in the outputs (the third output repeats
// the first). The values are those of the operations in the file's order, to
// the bit, with doubles and with Jets (Ceres' operators).
TEST(CompiledModel, RepeatedExpressionsAndSineCosinePairsComputedOnce) {
  const CompiledModel model = Compile(R"(states: {x: rad}
inputs: {u: "-"}
parameters: {k: {value: 2}}
equations:
  - x_dot = sin(x + 0.1)*cos(x + 0.1) + sin(x + 0.1)
outputs:
  a: {unit: "-", equation: sin(x)*k}
  b: {unit: "-", equation: cos(x)*3}
  c: {unit: "-", equation: sin(x)*k}
)");
  int sine_cosines = 0;
  for (const Instruction& i : model.tape().code)
    sine_cosines += i.op == OpCode::kSinCos;
  EXPECT_EQ(sine_cosines, 2);
  EXPECT_EQ(model.num_instructions(), 6u);
  const double x[] = {0.4}, u[] = {0.0}, p[] = {2.0};
  std::vector<double> w(static_cast<size_t>(model.workspace_size()));
  model.InitializeWorkspace(w.data());
  double xdot[1], y[3];
  model.Outputs(x, u, p, w.data(), y);
  model.ReadDerivatives(w.data(), xdot);
  const double t = 0.4 + 0.1;
  EXPECT_EQ(xdot[0], std::sin(t) * std::cos(t) + std::sin(t));
  EXPECT_EQ(y[0], std::sin(0.4) * 2.0);
  EXPECT_EQ(y[1], std::cos(0.4) * 3.0);
  EXPECT_EQ(y[2], y[0]);
  using Jet = ceres::Jet<double, 2>;
  const Jet X(0.4, 0), U[] = {Jet(0.0)}, P[] = {Jet(2.0, 1)};
  std::vector<Jet> jw(static_cast<size_t>(model.workspace_size()));
  model.InitializeWorkspace(jw.data());
  Jet jxdot[1], jy[3];
  model.TapeOutputs(&X, U, P, jw.data(), jy, jxdot);
  const Jet T = X + Jet(0.1);
  const Jet expected[] = {sin(T) * cos(T) + sin(T), sin(X) * P[0],
                          cos(X) * Jet(3.0)};
  for (int r = 0; r < 3; ++r) {
    const Jet& got = r == 0 ? jxdot[0] : jy[r - 1];
    EXPECT_EQ(got.a, expected[r].a) << r;
    EXPECT_EQ(got.v[0], expected[r].v[0]) << r;
    EXPECT_EQ(got.v[1], expected[r].v[1]) << r;
  }
}

TEST(CompiledModel, EachKindOfModelError) {
  // Unknown symbol with the closest known name, at its column.
  EXPECT_EQ(ErrorOf("states: {q: rad/s}\nparameters: {Mq: -1}\nequations:\n  - "
                    "q_dot = Mqq*q\noutputs: {q: rad/s}\n"),
            "m.yaml:4:13: unknown symbol 'Mqq' (did you mean 'Mq'?)");
  // Duplicate name.
  EXPECT_EQ(ErrorOf("states: {q: rad/s}\nparameters: {q: 1}\nequations: [q_dot "
                    "= q]\noutputs: {q: rad/s}\n"),
            "m.yaml:2:14: duplicate name 'q' (first declared on line 1)");
  // Missing equation for a state.
  EXPECT_EQ(ErrorOf("states: {alpha: rad, q: rad/s}\nequations: [q_dot = "
                    "-q]\noutputs: {q: rad/s}\n"),
            "m.yaml:1:10: state 'alpha' has no equation (add '- alpha_dot = "
            "...' under equations)");
  // Circular definitions, with the cycle.
  EXPECT_EQ(ErrorOf("states: {q: rad/s}\ndefinitions: [a = b + 1, b = "
                    "2*a]\nequations: [q_dot = a]\noutputs: {q: rad/s}\n"),
            "m.yaml:2:19: circular definitions: a -> b -> a");
  // An equation for something that is not a state.
  EXPECT_EQ(ErrorOf("states: {q: rad/s}\nequations: [q_dot = -q, r_dot = "
                    "0]\noutputs: {q: rad/s}\n"),
            "m.yaml:2:25: 'r_dot' is not the derivative of a state (equations "
            "are written "
            "'<state>_dot = ...') (did you mean 'q_dot'?)");
  // A function name used as a symbol.
  EXPECT_EQ(ErrorOf("states: {sin: rad}\nequations: [sin_dot = 0]\noutputs: "
                    "{sin: rad}\n"),
            "m.yaml:1:10: 'sin' is a function name; choose another name");
  // A state derivative is known only in outputs.
  EXPECT_EQ(ErrorOf("states: {q: rad/s}\ndefinitions: [a = q_dot]\nequations: "
                    "[q_dot = a]\noutputs: {q: rad/s}\n"),
            "m.yaml:2:19: unknown symbol 'q_dot'");
  // A typo in a definition nothing uses is still an error.
  EXPECT_EQ(ErrorOf("states: {q: rad/s}\ndefinitions: [unused = "
                    "qq]\nequations: [q_dot = -q]\noutputs: {q: rad/s}\n"),
            "m.yaml:2:24: unknown symbol 'qq' (did you mean 'q'?)");
}

// An affine model binds into x' = c + A x + B u; that product must equal the
// tape's value (to rounding: the coefficients are differences of tape values),
// and the models with a product of states must not be classified affine.
TEST(CompiledModel, AffineFormEqualsTheTape) {
  const CompiledModel model(Compile(R"(states: {a: rad, q: rad/s}
inputs: {de: rad}
parameters:
  Z0: {value: 0.01}
  Za: {value: -0.8}
  Mq: {value: -2.0}
  Mde: {value: -7.0}
constants:
  k: {value: 3}
definitions:
  - gain = k*Mq/2
equations:
  - a_dot = Z0 + Za*a + (1 + Z0)*q - 0.2*de/k
  - q_dot = -Za*4*a + gain*q + Mde*de
outputs:
  a: rad
)"));
  ASSERT_TRUE(model.is_affine());
  EXPECT_GT(model.num_invariant_instructions(), 0u);  // 1 + Z0, k*Mq/2, ...
  const std::vector<double> p = {0.01, -0.8, -2.0, -7.0};
  std::vector<double> w(static_cast<size_t>(model.workspace_size())), f(2),
      g(2);
  model.InitializeWorkspace(w.data());
  const double x[2] = {0.3, -0.7}, u[1] = {0.05};
  model.Derivatives(x, u, p.data(), w.data(), f.data());
  model.BindParameters(p.data(), w.data());
  model.BoundDerivatives(x, u, w.data(), g.data());
  for (int i = 0; i < 2; ++i) EXPECT_NEAR(g[i], f[i], 1e-14) << i;
  EXPECT_FALSE(Compile(R"(states: {a: rad, q: rad/s}
parameters: {Z: {value: 1}}
equations:
  - a_dot = Z*a*q
  - q_dot = a
outputs: {a: rad}
)")
                   .is_affine());
}

// The affine product after binding (unrolled for n <= 4 states and m < 8
// inputs, a loop otherwise) equals the tape's evaluation for every shape:
// x_i' = c_i + sum_j a_ij x_j + sum_j b_ij u_j with distinct coefficients.
TEST(CompiledModel, AffineProductOfEveryShapeMatchesTheTape) {
  for (const auto& [n, m] : std::vector<std::pair<int, int>>{{1, 0},
                                                             {2, 1},
                                                             {2, 2},
                                                             {3, 1},
                                                             {4, 1},
                                                             {4, 2},
                                                             {4, 3},
                                                             {5, 2},
                                                             {1, 9},
                                                             {2, 8}}) {
    std::string text = "states: {";
    for (int i = 0; i < n; ++i)
      text += (i ? ", x" : "x") + std::to_string(i) + ": m";
    text += "}\ninputs: {";
    for (int j = 0; j < m; ++j)
      text += (j ? ", u" : "u") + std::to_string(j) + ": m";
    text += "}\nequations:\n";
    for (int i = 0; i < n; ++i) {
      text += "  - x" + std::to_string(i) +
              "_dot = " + std::to_string(0.1 * i + 0.05);
      for (int j = 0; j < n; ++j)
        text += " + " + std::to_string(0.01 * (7 * i + j + 1)) + "*x" +
                std::to_string(j);
      for (int j = 0; j < m; ++j)
        text += " - " + std::to_string(0.03 * (5 * i + j + 1)) + "*u" +
                std::to_string(j);
      text += "\n";
    }
    text += "outputs: {x0: m}\n";
    const CompiledModel model = Compile(text);
    ASSERT_TRUE(model.is_affine()) << n << "x" << m;
    std::vector<double> w(static_cast<size_t>(model.workspace_size())), f(n),
        g(n), x(n), u(std::max(m, 1)), p;
    for (int i = 0; i < n; ++i) x[i] = 0.3 - 0.2 * i;
    for (int j = 0; j < m; ++j) u[j] = 0.05 + 0.01 * j;
    model.InitializeWorkspace(w.data());
    model.Derivatives(x.data(), u.data(), p.data(), w.data(), f.data());
    model.BindParameters(p.data(), w.data());
    model.BoundDerivatives(x.data(), u.data(), w.data(), g.data());
    for (int i = 0; i < n; ++i)
      EXPECT_NEAR(g[i], f[i], 1e-14) << n << "x" << m << " row " << i;
  }
}

}  // namespace
}  // namespace flightid

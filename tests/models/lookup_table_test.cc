// Lookup tables in model files (flightid/core/expression.h, LookupTable):
// linear and bilinear interpolation reproduce functions of that form exactly,
// hold the end values outside the breakpoints, carry exact slopes in Jets, and
// a model whose tables hold a linear law simulates and linearizes as the model
// with the law written out.
#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <cmath>

#include "flightid/core/error.h"
#include "flightid/io/model_file.h"
#include "flightid/models/linearize.h"
#include "flightid/simulate/model_simulation.h"
#include "test_util.h"

namespace flightid {
namespace {

using Jet = ceres::Jet<double, 2>;

TEST(LookupTable, InterpolatesExactlyAndHoldsTheEnds) {
  LookupTable t;
  t.name = "f";
  t.x = {0, 1, 3};
  for (double x : t.x) t.values.push_back(2 * x + 1);
  for (double x : {0.0, 0.25, 1.0, 2.2, 3.0})
    EXPECT_DOUBLE_EQ(t(x, x), 2 * x + 1) << x;
  EXPECT_EQ(t(-1.0, -1.0), 1.0);
  EXPECT_EQ(t(5.0, 5.0), 7.0);
  const Jet inside(2.2, 0), outside(4.0, 0);
  EXPECT_DOUBLE_EQ(t(inside, inside).v[0], 2.0);  // the slope
  EXPECT_EQ(t(outside, outside).v[0], 0.0);       // held: no slope

  // 2-D: f = 1 + 2x + 3y + 4xy is bilinear, so reproduced everywhere.
  LookupTable b;
  b.name = "g";
  b.x = {0, 1, 2};
  b.y = {0, 1};
  for (double x : b.x)
    for (double y : b.y) b.values.push_back(1 + 2 * x + 3 * y + 4 * x * y);
  for (double x : {0.0, 0.3, 1.7, 2.0}) {
    for (double y : {0.0, 0.6, 1.0}) {
      EXPECT_NEAR(b(x, y), 1 + 2 * x + 3 * y + 4 * x * y, 1e-14) << x << y;
      const Jet jx(x, 0), jy(y, 1);
      const Jet g = b(jx, jy);
      if (x < 2.0 && y < 1.0) {  // inside a cell: the exact gradient
        EXPECT_NEAR(g.v[0], 2 + 4 * y, 1e-13);
        EXPECT_NEAR(g.v[1], 3 + 4 * x, 1e-13);
      }
    }
  }
}

// The same short-period law twice: Mde*de written out, and read from a table
// of it over [-0.5, 0.5] rad (linear, so exact).
const char* Model(bool table) {
  return table ? R"(
name: tabled
states: {alpha: rad, q: rad/s}
inputs: {de: rad}
parameters: {Za: -1.2, Ma: -4.0, Mq: -1.5}
tables:
  Mde_table:
    breakpoints: [-28.6478897565, 0, 28.6478897565]
    breakpoint_unit: deg
    values: [3.0, 0.0, -3.0]
    unit: 1/s^2
  Zq_table:
    breakpoints: [[-1, 1], [-1, 1]]
    values: [[-1.9, -0.1], [0.1, 1.9]]
equations:
  - alpha_dot = Za*alpha + q + Zq_table(alpha, q) - alpha - 0.9*q
  - q_dot = Ma*alpha + Mq*q + Mde_table(de)
outputs: {alpha: rad, q: rad/s}
)"
               : R"(
name: written
states: {alpha: rad, q: rad/s}
inputs: {de: rad}
parameters: {Za: -1.2, Ma: -4.0, Mq: -1.5}
equations:
  - alpha_dot = Za*alpha + q
  - q_dot = Ma*alpha + Mq*q - 6.0*de
outputs: {alpha: rad, q: rad/s}
)";
}

TEST(LookupTable, TabledModelMatchesTheWrittenOne) {
  // Zq_table(alpha, q) = alpha + 0.9 q on [-1, 1]^2 (bilinear with no cross
  // term), cancelled in the equation; Mde_table(de) = -6 de.
  const CompiledModel a(io::ParseModelFile(Model(true), "tabled.yaml")),
      b(io::ParseModelFile(Model(false), "written.yaml"));
  EXPECT_FALSE(a.is_affine());  // tables are nonlinear in general
  const int n = 200;
  Eigen::MatrixXd inputs(n, 1);
  for (int k = 0; k < n; ++k) inputs(k, 0) = 0.05 * std::sin(0.3 * k);
  const std::vector<double> p = {-1.2, -4.0, -1.5}, x0 = {0.02, 0.0};
  std::vector<double> ya(2 * n), yb(2 * n), w;
  ASSERT_EQ(SimulateOutputs(a, inputs, 0.02, InputInterpolation::kLinear,
                            p.data(), x0.data(), {0, 1}, w, ya.data()),
            -1);
  ASSERT_EQ(SimulateOutputs(b, inputs, 0.02, InputInterpolation::kLinear,
                            p.data(), x0.data(), {0, 1}, w, yb.data()),
            -1);
  for (int k = 0; k < 2 * n; ++k) EXPECT_NEAR(ya[k], yb[k], 1e-13) << k;
  const StateSpaceModel la = LinearizeModel(a, p, {0.01, 0.02}, {0.01}),
                        lb = LinearizeModel(b, p, {0.01, 0.02}, {0.01});
  EXPECT_LT((la.A - lb.A).norm(), 1e-12);
  // B: the breakpoints are +-0.5 rad written in degrees to 12 digits, so the
  // table's slope is -6 to 1e-11 relative.
  EXPECT_LT((la.B - lb.B).norm(), 6 * 1e-11);
}

TEST(LookupTable, MistakesAreNamed) {
  const std::string base = R"(
states: {alpha: rad, q: rad/s}
inputs: {de: rad}
parameters: {Ma: -4.0}
equations:
  - alpha_dot = q
  - q_dot = Ma*alpha + CmTable(de)
outputs: {alpha: rad}
)";
  auto message = [&](const std::string& tables) {
    return testing::MessageOf<InputError>(
        [&] { CompiledModel(io::ParseModelFile(base + tables, "m.yaml")); });
  };
  EXPECT_NE(message("tables: {CmTable: {breakpoints: [0, 0], values: [1, 2]}}")
                .find("breakpoints must increase strictly"),
            std::string::npos);
  EXPECT_NE(message("tables: {CmTable: {breakpoints: [0, 1], values: [1]}}")
                .find("expected 2 values"),
            std::string::npos);
  EXPECT_NE(message("tables: {CmTable: {breakpoints: [[0, 1], [0, 1]], "
                    "values: [[1, 2], [3, 4]]}}")
                .find("table CmTable is 2-D: it takes 2 arguments, got 1"),
            std::string::npos);
  EXPECT_NE(message("tables: {CmTabel: {breakpoints: [0, 1], values: [1, 2]}}")
                .find("did you mean 'CmTabel'"),
            std::string::npos);
  EXPECT_NE(message("tables: {Ma: {breakpoints: [0, 1], values: [1, 2]}}")
                .find("'Ma' is the name of a table"),
            std::string::npos);
}

}  // namespace
}  // namespace flightid

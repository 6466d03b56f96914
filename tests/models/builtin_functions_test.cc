// The built-in functions of model files (flightid/models/builtin_functions.h)
// against the C++ they are written from: the 1976 standard atmosphere
// (flightid/atmosphere/standard_atmosphere.h) and the Euler-angle kinematics
// (flightid/frames/kinematics.h), through the compiled tape with doubles and
// with Jets.
#include "flightid/models/builtin_functions.h"

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <cmath>

#include "flightid/atmosphere/standard_atmosphere.h"
#include "flightid/core/error.h"
#include "flightid/frames/kinematics.h"
#include "flightid/io/model_file.h"
#include "flightid/models/compiled_model.h"
#include "flightid/models/unit_check.h"
#include "test_util.h"

namespace flightid {
namespace {

// A model whose outputs are the built-ins of its one state h (and of the
// Euler angles and rates as inputs).
const char* kModel = R"yaml(name: builtins
states: {h: m}
inputs: {phi: rad, theta: rad, p: rad/s, q: rad/s, r: rad/s}
equations:
  - h_dot = 0
outputs:
  rho: {unit: kg/m^3, equation: density(h)}
  P: {unit: Pa, equation: pressure(h)}
  T: {unit: K, equation: temperature(h)}
  a: {unit: m/s, equation: speed_of_sound(h)}
  phi_rate: {unit: rad/s, equation: "euler_phi_dot(phi, theta, p, q, r)"}
  theta_rate: {unit: rad/s, equation: "euler_theta_dot(phi, q, r)"}
  psi_rate: {unit: rad/s, equation: "euler_psi_dot(phi, theta, q, r)"}
)yaml";

template <typename T>
std::vector<T> Outputs(const CompiledModel& m, T h, const T* u) {
  std::vector<T> w(static_cast<size_t>(m.workspace_size())), y(7), p;
  m.InitializeWorkspace(w.data());
  m.Outputs(&h, u, p.data(), w.data(), y.data());
  return y;
}

// Every 250 m from sea level to 86 km, across all seven layers: the
// expression and the standard's own code agree to rounding. The expression
// takes about 100 operations per value, each with a relative error below
// 1.1e-16, so 1e-12 is a bound with room.
TEST(BuiltinFunctions, AtmosphereEqualsTheStandard) {
  const CompiledModel model(io::ParseModelFile(kModel, "builtins.yaml"));
  const double u[5] = {0, 0, 0, 0, 0};
  for (double h = 0; h <= 86000; h += 250) {
    const AtmosphereState s = StandardAtmosphere(h);
    const std::vector<double> y = Outputs(model, h, u);
    EXPECT_NEAR(y[0], s.density, 1e-12 * s.density) << h;
    EXPECT_NEAR(y[1], s.pressure, 1e-12 * s.pressure) << h;
    if (h <= 80000) {  // the kinetic temperature is T_M below 80 km
      EXPECT_NEAR(y[2], s.temperature, 1e-12 * s.temperature) << h;
    }
    EXPECT_NEAR(y[3], s.speed_of_sound, 1e-12 * s.speed_of_sound) << h;
  }
  // Held at the end values outside the standard's range.
  EXPECT_EQ(Outputs(model, -100.0, u)[0], Outputs(model, 0.0, u)[0]);
  EXPECT_EQ(Outputs(model, 90000.0, u)[1], Outputs(model, 86000.0, u)[1]);
}

// The Jet derivative of density is the hydrostatic law's: d rho / dh =
// rho (-g0 M0 / (R* T) - (dT/dh) / T) (dH/dh), checked against a central
// difference of the standard (error O(dh^2) with dh = 1 m: below 1e-7
// relative away from the layer boundaries).
TEST(BuiltinFunctions, DensityDerivativeIsExact) {
  const CompiledModel model(io::ParseModelFile(kModel, "builtins.yaml"));
  using J = ceres::Jet<double, 4>;
  const J u[5] = {J(0), J(0), J(0), J(0), J(0)};
  for (double h : {500.0, 4000.0, 15000.0, 25000.0, 40000.0, 60000.0}) {
    const std::vector<J> y = Outputs(model, J(h, 0), u);
    const double fd = (StandardAtmosphere(h + 1).density -
                       StandardAtmosphere(h - 1).density) /
                      2.0;
    EXPECT_NEAR(y[0].v[0], fd, 1e-7 * std::abs(fd)) << h;
  }
}

TEST(BuiltinFunctions, EulerRatesEqualTheKinematics) {
  const CompiledModel model(io::ParseModelFile(kModel, "builtins.yaml"));
  const double u[5] = {0.3, -0.4, 0.05, -0.02, 0.07};
  const std::vector<double> y = Outputs(model, 0.0, u);
  const Vector3<double> rates = EulerRatesFromBodyRates(
      Vector3<double>(u[0], u[1], 0.0), Vector3<double>(u[2], u[3], u[4]));
  EXPECT_NEAR(y[4], rates[0], 1e-15);
  EXPECT_NEAR(y[5], rates[1], 1e-15);
  EXPECT_NEAR(y[6], rates[2], 1e-15);
}

// The dimensional analysis checks the arguments against the declared units:
// an altitude in seconds is an error naming the argument.
TEST(BuiltinFunctions, ArgumentsAreUnitChecked) {
  EXPECT_TRUE(
      CheckModelUnits(io::ParseModelFile(kModel, "builtins.yaml")).empty());
  const ModelDefinition wrong = io::ParseModelFile(
      "states: {t: s}\nequations:\n  - t_dot = 1\noutputs:\n  rho: {unit: "
      "kg/m^3, equation: density(t)}\n",
      "wrong.yaml");
  const std::vector<UnitProblem> problems = CheckModelUnits(wrong);
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_NE(problems[0].message.find("the argument h of density (in m)"),
            std::string::npos)
      << problems[0].ToString();
  // A call with the wrong number of arguments names them.
  EXPECT_NE(testing::MessageOf<InputError>([] {
              CompiledModel(io::ParseModelFile(
                  "states: {h: m}\nequations:\n  - h_dot = 0\noutputs:\n  "
                  "x: {unit: -, equation: \"euler_theta_dot(h, h)\"}\n",
                  "arity.yaml"));
            }).find("euler_theta_dot takes 3 arguments (phi, q, r), got 2"),
            std::string::npos);
}

}  // namespace
}  // namespace flightid

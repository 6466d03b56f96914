#include "flightid/models/coefficients.h"

#include <gtest/gtest.h>

namespace flightid {
namespace {

ReferenceQuantities Reference() {
  ReferenceQuantities r;
  r.dynamic_pressure = 6000.0, r.wing_area = 30.0, r.chord = 2.0, r.span = 15.0,
  r.mass = 6000.0;
  r.Ix = 2.0e4, r.Iy = 5.0e4, r.Iz = 6.5e4, r.airspeed = 100.0;
  return r;
}

// Hand arithmetic: qbar S = 180000 N.
//   Za  = qbar S CZa / m           = 180000 * (-4.5) / 6000                 =
//   -135 m/s^2 Mq  = qbar S c^2 Cmq / (2 Iy V) = 180000 * 4 * (-12) / (2 * 5e4
//   * 100)  = -0.864 1/s Xu  = qbar S (2 CX0 + CXu) / (m V) = 180000 *
//   (2*(-0.03) + (-0.01)) / 6e5 = -0.021 1/s Lp  = qbar S b^2 Clp / (2 Ix V) =
//   180000 * 225 * (-0.45) / (4e6)       = -4.55625 1/s
TEST(Coefficients, DimensionalDerivativesByHand) {
  const NamedValues c = {{"CZa", -4.5},
                         {"Cmq", -12.0},
                         {"CX0", -0.03},
                         {"CXu", -0.01},
                         {"Clp", -0.45}};
  const NamedValues d = DimensionalFromCoefficients(c, Reference());
  EXPECT_NEAR(d.at("Za"), -135.0, 1e-12);
  EXPECT_NEAR(d.at("Mq"), -0.864, 1e-12);
  EXPECT_NEAR(d.at("Xu"), -0.021, 1e-12);
  EXPECT_NEAR(d.at("Lp"), -4.55625, 1e-12);
}

TEST(Coefficients, RoundTripEveryCoefficient) {
  const NamedValues c = {
      {"CXa", 0.3},    {"CXq", 0.1},     {"CXde", 0.02}, {"CZa", -5.0},
      {"CZq", -4.0},   {"CZadot", -1.0}, {"CZde", -0.4}, {"Cma", -0.8},
      {"Cmq", -15.0},  {"Cmadot", -5.0}, {"Cmde", -1.2}, {"CYb", -0.6},
      {"CYp", 0.05},   {"CYr", 0.3},     {"CYda", 0.0},  {"CYdr", 0.15},
      {"Clb", -0.1},   {"Clp", -0.45},   {"Clr", 0.1},   {"Clda", 0.15},
      {"Cldr", 0.01},  {"Cnb", 0.12},    {"Cnp", -0.03}, {"Cnr", -0.15},
      {"Cnda", 0.005}, {"Cndr", -0.07},  {"CXu", -0.01}, {"CZu", -0.05},
      {"Cmu", 0.002}};
  const NamedValues trim = {{"CX0", -0.03}, {"CZ0", -0.4}, {"Cm0", 0.0}};
  NamedValues with_trim = c;
  with_trim.insert(trim.begin(), trim.end());
  const NamedValues d = DimensionalFromCoefficients(with_trim, Reference());
  EXPECT_EQ(d.size(), c.size());
  const NamedValues back = CoefficientsFromDimensional(d, Reference(), trim);
  for (const auto& [name, value] : c)
    EXPECT_NEAR(back.at(name), value, 1e-12 * std::abs(value) + 1e-15) << name;
}

TEST(Coefficients, LiftDragToStabilityAxes) {
  const NamedValues s = StabilityAxisFromLiftDrag(
      {{"CL0", 0.4}, {"CD0", 0.03}, {"CLa", 5.0}, {"CDa", 0.2}});
  EXPECT_DOUBLE_EQ(s.at("CXa"), 0.4 - 0.2);
  EXPECT_DOUBLE_EQ(s.at("CZa"), -5.0 - 0.03);
  EXPECT_DOUBLE_EQ(s.at("CZ0"), -0.4);
}

}  // namespace
}  // namespace flightid

#include "flightid/models/derivative_table.h"

#include <gtest/gtest.h>

#include "flightid/core/error.h"
#include "test_util.h"

namespace flightid {
namespace {

std::string ErrorOf(const std::string& text) {
  try {
    InterpretDerivativeTable(io::ParseParameterTable(text, "a.csv"));
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(DerivativeTable, Nt33aIsBodyAxesWithPrimedLateral) {
  const AircraftData a = ReadAircraftTable(
      testing::SourcePath("datasets/aircraft/nt33a/derivatives.csv"));
  ASSERT_TRUE(a.longitudinal_body.has_value());
  EXPECT_FALSE(a.longitudinal_stability.has_value());
  ASSERT_TRUE(a.lateral_primed.has_value());
  EXPECT_NEAR(a.condition.airspeed, 228.0 * 0.3048, 1e-12);
  EXPECT_NEAR(a.condition.alpha0, 2.20 * 3.14159265358979323846 / 180.0, 1e-15);
  EXPECT_NEAR(a.longitudinal_body->Mw, -0.00827 / 0.3048, 1e-15);
  ASSERT_EQ(a.lateral_primed->controls.size(),
            2u);  // da (L', N' only) and dr (with Y*)
  EXPECT_EQ(a.published_modes.size(), 9u);
  EXPECT_NEAR(a.mass, 11800 * 0.45359237, 1e-9);  // W [lbf] / g0 in kg
}

TEST(DerivativeTable, UnknownNameSuggestsTheClosest) {
  EXPECT_EQ(ErrorOf("name,value,unit\nV,100,m/s\nMqq,-1,1/s\n"),
            "a.csv:3:1: unknown name 'Mqq' (did you mean 'Mq'?)");
  EXPECT_NE(ErrorOf("name,value,unit\nmode.phugoid.omega,0.1,rad/s\n")
                .find("unknown modal value"),
            std::string::npos);
}

TEST(DerivativeTable, WrongDimensionNamesTheExpectedUnit) {
  EXPECT_EQ(ErrorOf("name,value,unit\nV,100,m/s\nMq,-1,1/s^2\n"),
            "a.csv:3:3: Mq has unit '1/s^2' (1/s^2) but needs a unit of 1/s");
}

TEST(DerivativeTable, StructuralErrors) {
  EXPECT_NE(ErrorOf("name,value,unit\nV,100,m/s\nXa,1,m/s^2\nXw,0.1,1/s\n")
                .find("mixes body-axis"),
            std::string::npos);
  EXPECT_NE(ErrorOf("name,value,unit\nMq,-1,1/s\n").find("no airspeed V"),
            std::string::npos);
  EXPECT_NE(ErrorOf("name,value,unit\nV,100,m/s\nLp,-1,1/s\n")
                .find("need the inertias"),
            std::string::npos);
}

TEST(DerivativeTable, AliasesAndStabilityAxes) {
  const AircraftData a = InterpretDerivativeTable(
      io::ParseParameterTable("name,value,unit\nV,100,m/s\nZalpha,-200,m/"
                              "s^2\nMalpha,-5,1/s^2\nMq,-1,1/s\nMde,-8,1/s^2\n",
                              "a.csv"));
  ASSERT_TRUE(a.longitudinal_stability.has_value());
  EXPECT_DOUBLE_EQ(a.longitudinal_stability->Za, -200.0);
  ASSERT_EQ(a.longitudinal_stability->controls.size(), 1u);
  EXPECT_DOUBLE_EQ(a.longitudinal_stability->controls[0].M, -8.0);
}

}  // namespace
}  // namespace flightid

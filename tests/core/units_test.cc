#include "flightid/core/units.h"

#include <gtest/gtest.h>

namespace flightid {
namespace {

Unit Parse(const std::string& text) {
  std::string why;
  const auto u = ParseUnit(text, &why);
  EXPECT_TRUE(u.has_value()) << text << ": " << why;
  return u.value_or(Unit{});
}

// Exact definitions: 1 ft = 0.3048 m, 1 lb = 0.45359237 kg, g0 = 9.80665 m/s^2
// (NIST SP 811).
TEST(Units, ExactConversionFactors) {
  EXPECT_DOUBLE_EQ(Parse("ft").to_si, 0.3048);
  EXPECT_DOUBLE_EQ(Parse("kt").to_si, 1852.0 / 3600.0);
  EXPECT_DOUBLE_EQ(Parse("lbf").to_si, 0.45359237 * 9.80665);
  EXPECT_DOUBLE_EQ(Parse("slug").to_si, 0.45359237 * 9.80665 / 0.3048);
  EXPECT_DOUBLE_EQ(Parse("deg").to_si, 3.14159265358979323846 / 180.0);
  EXPECT_DOUBLE_EQ(Parse("g").to_si, 9.80665);
}

TEST(Units, CompoundExpressionsOfTheReferenceTables) {
  const Unit per_s_ft = Parse("1/(s*ft)");
  EXPECT_DOUBLE_EQ(per_s_ft.to_si, 1.0 / 0.3048);
  EXPECT_EQ(per_s_ft.dimension, dim::kPerLengthTime);
  const Unit xde = Parse("ft/s^2/rad");
  EXPECT_DOUBLE_EQ(xde.to_si, 0.3048);
  EXPECT_EQ(xde.dimension, dim::kAcceleration);
  const Unit inertia = Parse("slug*ft^2");
  EXPECT_NEAR(inertia.to_si, 1.3558179483314, 1e-12);  // kg m^2 per slug ft^2
  EXPECT_EQ(inertia.dimension, dim::kInertia);
  EXPECT_EQ(Parse("lbf/ft^2").dimension, dim::kPressure);
  EXPECT_NEAR(Parse("lbf/ft^2").to_si, 47.880258980336, 1e-9);  // Pa per psf
  EXPECT_EQ(Parse("1/s^2").dimension, dim::kAngularAcceleration);
  EXPECT_EQ(Parse("-").dimension, dim::kNone);
  EXPECT_EQ(Parse("").dimension, dim::kNone);
  EXPECT_EQ(Parse("deg/s").dimension, dim::kFrequency);
  EXPECT_EQ(Parse("m*s^-2").dimension, dim::kAcceleration);
}

TEST(Units, UnknownUnitNamesTheSymbolAndColumn) {
  std::string why;
  EXPECT_FALSE(ParseUnit("ft/sec", &why).has_value());
  EXPECT_NE(why.find("unknown unit 'sec'"), std::string::npos) << why;
  EXPECT_NE(why.find("column 4"), std::string::npos) << why;
  EXPECT_FALSE(ParseUnit("ft^x", &why).has_value());
  EXPECT_NE(why.find("exponent"), std::string::npos) << why;
  EXPECT_FALSE(ParseUnit("(ft", &why).has_value());
  EXPECT_FALSE(ParseUnit("ft)", &why).has_value());
  // Exponents past int once escaped as std::out_of_range (found by the
  // model-file fuzzer): now a refusal naming the exponent.
  EXPECT_FALSE(ParseUnit("m^99999999999", &why).has_value());
  EXPECT_NE(why.find("exponent 99999999999 out of range"), std::string::npos)
      << why;
  EXPECT_FALSE(ParseUnit("m^-65", &why).has_value());
  // Nested powers that would overflow the exponents are refused too.
  EXPECT_FALSE(ParseUnit("((((((m^64)^64)^64)^64)^64)^64)", &why).has_value());
  EXPECT_NE(why.find("beyond 64"), std::string::npos) << why;
  EXPECT_FALSE(ParseUnit("((rad^8)^8)^8", &why).has_value());
  ASSERT_TRUE(ParseUnit("(m^8)^8", &why).has_value()) << why;
  ASSERT_TRUE(ParseUnit("m^+2", &why).has_value()) << why;
  EXPECT_EQ(ParseUnit("m^+2", &why)->dimension,
            ParseUnit("m^2", &why)->dimension);
}

// Angles are dimensionless; the unit keeps the exponent of rad as written, for
// messages.
TEST(Units, AnglesAreDimensionlessAndCounted) {
  EXPECT_EQ(Parse("rad").dimension, dim::kNone);
  EXPECT_EQ(Parse("rad").dimension, Parse("-").dimension);
  EXPECT_EQ(Parse("rad/s").dimension, Parse("1/s").dimension);
  EXPECT_EQ(Parse("rad").angle, 1);
  EXPECT_EQ(Parse("deg/s").angle, 1);
  EXPECT_EQ(Parse("1/rad").angle, -1);
  EXPECT_EQ(Parse("ft/s^2/rad").angle, -1);
  EXPECT_EQ(Parse("(rad/s)^2").angle, 2);
  EXPECT_EQ(Parse("rpm").angle, 1);
  EXPECT_EQ(Parse("1/s").angle, 0);
  EXPECT_EQ(Parse("-").angle, 0);
}

TEST(Units, SiUnitStrings) {
  EXPECT_EQ(dim::kAcceleration.SiUnit(), "m/s^2");
  EXPECT_EQ(dim::kFrequency.SiUnit(), "1/s");
  EXPECT_EQ(dim::kInertia.SiUnit(), "kg*m^2");
  EXPECT_EQ(dim::kPerLengthTime.SiUnit(), "1/(m*s)");
  EXPECT_EQ(dim::kNone.SiUnit(), "-");
}

}  // namespace
}  // namespace flightid

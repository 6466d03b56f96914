// Physical units: parsing of unit expressions ("ft/s^2/rad", "1/(s*ft)",
// "slug*ft^2", "kt") into a factor to SI and a dimension. SI is used everywhere
// inside flightid; conversion happens at the I/O boundary (STYLE.md, "frames
// and units in names").
//
// Angles are dimensionless (rad = 1, deg = pi/180), so "1/s^2" and "1/s^2/rad"
// conform; the factor still converts degrees. "g" is standard gravity (9.80665
// m/s^2, the flight-test meaning of "g"), not the gram.
#pragma once

#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>
#include <utility>

namespace flightid {

// Exponents of the SI base dimensions that flight mechanics needs.
struct Dimension {
  int length = 0;
  int mass = 0;
  int time = 0;
  int temperature = 0;

  bool operator==(const Dimension& other) const;
  bool operator!=(const Dimension& other) const { return !(*this == other); }
  Dimension operator*(const Dimension& other) const;
  Dimension operator/(const Dimension& other) const;
  Dimension Power(int exponent) const;
  bool IsDimensionless() const { return *this == Dimension{}; }
  // The SI unit of this dimension, e.g. "m/s^2", "kg*m^2", "1/s", "-".
  std::string SiUnit() const;
};

// Unit symbols with exponents written as SI prints them: {{"kg", 1}, {"m", 1},
// {"s", -2}} -> "kg*m/s^2"; {{"s", -1}} -> "1/s"; nothing -> "-"; a
// compound denominator in parentheses.
std::string UnitSymbol(
    std::initializer_list<std::pair<const char*, int>> factors);

struct Unit {
  double to_si = 1.0;  // value_si = value * to_si
  Dimension dimension;
  // The exponent of the plane angle as written (rad, deg, crad, rev; rpm and
  // Hz count as rev/min and rev/s). Angles are dimensionless, so the dimension
  // does not hold it; messages use it to print rad/s^2 rather than 1/s^2.
  int angle = 0;
};

// Parses a unit expression: products '*', quotients '/', integer powers '^n'
// (or "^-n"), parentheses, the number 1, and the names listed in units.cc. "-",
// "" and "1" are dimensionless. Returns nullopt and says why (naming the
// unknown symbol and its column).
std::optional<Unit> ParseUnit(std::string_view text, std::string* why);

// Degrees per radian, for the few places that print an angle in degrees.
inline constexpr double kDegreesPerRadian = 57.295779513082320876798;

// Well-known dimensions, for checking tables.
namespace dim {
inline constexpr Dimension kNone{};
inline constexpr Dimension kLength{1, 0, 0, 0};
inline constexpr Dimension kMass{0, 1, 0, 0};
inline constexpr Dimension kTime{0, 0, 1, 0};
inline constexpr Dimension kTemperature{0, 0, 0, 1};
inline constexpr Dimension kVelocity{1, 0, -1, 0};
inline constexpr Dimension kAcceleration{1, 0, -2, 0};
inline constexpr Dimension kFrequency{0, 0, -1, 0};            // 1/s, rad/s
inline constexpr Dimension kAngularAcceleration{0, 0, -2, 0};  // 1/s^2
inline constexpr Dimension kForce{1, 1, -2, 0};
inline constexpr Dimension kPressure{-1, 1, -2, 0};
inline constexpr Dimension kArea{2, 0, 0, 0};
inline constexpr Dimension kInertia{2, 1, 0, 0};
inline constexpr Dimension kDensity{-3, 1, 0, 0};
inline constexpr Dimension kPerLength{-1, 0, 0, 0};
inline constexpr Dimension kPerLengthTime{-1, 0, -1, 0};
}  // namespace dim

}  // namespace flightid

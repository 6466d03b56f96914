#include "flightid/core/units.h"

#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <map>

namespace flightid {

bool Dimension::operator==(const Dimension& o) const {
  return length == o.length && mass == o.mass && time == o.time &&
         temperature == o.temperature;
}
Dimension Dimension::operator*(const Dimension& o) const {
  return {length + o.length, mass + o.mass, time + o.time,
          temperature + o.temperature};
}
Dimension Dimension::operator/(const Dimension& o) const {
  return {length - o.length, mass - o.mass, time - o.time,
          temperature - o.temperature};
}
Dimension Dimension::Power(int e) const {
  return {length * e, mass * e, time * e, temperature * e};
}

std::string UnitSymbol(
    std::initializer_list<std::pair<const char*, int>> factors) {
  std::string numerator, denominator;
  auto add = [](std::string* s, const char* symbol, int exponent) {
    if (exponent == 0) return;
    if (!s->empty()) *s += "*";
    *s += symbol;
    if (exponent != 1) *s += "^" + std::to_string(exponent);
  };
  for (const auto& [symbol, e] : factors)
    add(e > 0 ? &numerator : &denominator, symbol, std::abs(e));
  if (numerator.empty() && denominator.empty()) return "-";
  if (numerator.empty()) numerator = "1";
  if (denominator.empty()) return numerator;
  const bool compound = denominator.find('*') != std::string::npos;
  return numerator + "/" + (compound ? "(" + denominator + ")" : denominator);
}

std::string Dimension::SiUnit() const {
  return UnitSymbol(
      {{"kg", mass}, {"m", length}, {"K", temperature}, {"s", time}});
}

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kFoot = 0.3048;              // exact, by definition
constexpr double kPound = 0.45359237;         // kg, exact
constexpr double kStandardGravity = 9.80665;  // m/s^2, exact
constexpr double kPoundForce = kPound * kStandardGravity;
constexpr double kSlug = kPoundForce / kFoot;  // lbf*s^2/ft in kg

const std::map<std::string, Unit>& UnitTable() {
  static const std::map<std::string, Unit> table = {
      {"m", {1.0, dim::kLength}},
      {"km", {1000.0, dim::kLength}},
      {"cm", {0.01, dim::kLength}},
      {"mm", {0.001, dim::kLength}},
      {"ft", {kFoot, dim::kLength}},
      {"in", {0.0254, dim::kLength}},
      {"nmi", {1852.0, dim::kLength}},
      {"mi", {1609.344, dim::kLength}},
      {"kg", {1.0, dim::kMass}},
      {"slug", {kSlug, dim::kMass}},
      {"lbm", {kPound, dim::kMass}},
      {"s", {1.0, dim::kTime}},
      {"ms", {0.001, dim::kTime}},
      {"min", {60.0, dim::kTime}},
      {"h", {3600.0, dim::kTime}},
      {"K", {1.0, dim::kTemperature}},
      {"R",
       {5.0 / 9.0,
        dim::kTemperature}},  // Rankine (temperature differences and absolutes)
      {"N", {1.0, dim::kForce}},
      {"kN", {1000.0, dim::kForce}},
      {"lbf", {kPoundForce, dim::kForce}},
      {"lb",
       {kPoundForce, dim::kForce}},  // flight-test tables use lb for weight
      {"Pa", {1.0, dim::kPressure}},
      {"hPa", {100.0, dim::kPressure}},
      {"kPa", {1000.0, dim::kPressure}},
      {"psf", {kPoundForce / (kFoot * kFoot), dim::kPressure}},
      {"psi", {kPoundForce / (0.0254 * 0.0254), dim::kPressure}},
      {"rad", {1.0, dim::kNone, 1}},
      {"deg", {kPi / 180.0, dim::kNone, 1}},
      {"crad", {0.01, dim::kNone, 1}},
      {"rev", {2.0 * kPi, dim::kNone, 1}},
      {"rpm", {2.0 * kPi / 60.0, dim::kFrequency, 1}},
      // Hz as an angular rate: 1 Hz = 2*pi rad/s.
      {"Hz", {2.0 * kPi, dim::kFrequency, 1}},
      {"kt", {1852.0 / 3600.0, dim::kVelocity}},
      {"kts", {1852.0 / 3600.0, dim::kVelocity}},
      {"mph", {1609.344 / 3600.0, dim::kVelocity}},
      {"kmh", {1000.0 / 3600.0, dim::kVelocity}},
      {"g", {kStandardGravity, dim::kAcceleration}},
      {"percent", {0.01, dim::kNone}},
      {"%", {0.01, dim::kNone}},
      {"-", {1.0, dim::kNone}},
      {"nd", {1.0, dim::kNone}},
  };
  return table;
}

// Recursive-descent parser:  expr := term (('*'|'/') term)* ;  term := atom
// ('^' int)? ; atom := name | number | '(' expr ')'.
class UnitParser {
 public:
  UnitParser(std::string_view text, std::string* why)
      : text_(text), why_(why) {}

  std::optional<Unit> Parse() {
    SkipSpace();
    if (pos_ == text_.size()) return Unit{};
    auto unit = Expression();
    if (!unit) return std::nullopt;
    SkipSpace();
    if (pos_ != text_.size())
      return Fail("unexpected '" + std::string(1, text_[pos_]) + "'");
    return unit;
  }

 private:
  std::optional<Unit> Expression() {
    auto left = Term();
    if (!left) return std::nullopt;
    for (;;) {
      SkipSpace();
      if (pos_ >= text_.size() || (text_[pos_] != '*' && text_[pos_] != '/'))
        return left;
      const char op = text_[pos_++];
      auto right = Term();
      if (!right) return std::nullopt;
      if (op == '*') {
        left->to_si *= right->to_si;
        left->dimension = left->dimension * right->dimension;
        left->angle += right->angle;
      } else {
        left->to_si /= right->to_si;
        left->dimension = left->dimension / right->dimension;
        left->angle -= right->angle;
      }
    }
  }

  std::optional<Unit> Term() {
    auto base = Atom();
    if (!base) return std::nullopt;
    SkipSpace();
    if (pos_ < text_.size() && text_[pos_] == '^') {
      ++pos_;
      SkipSpace();
      size_t start = pos_;
      if (pos_ < text_.size() && (text_[pos_] == '-' || text_[pos_] == '+'))
        ++pos_;
      while (pos_ < text_.size() &&
             std::isdigit(static_cast<unsigned char>(text_[pos_])))
        ++pos_;
      if (pos_ == start ||
          !std::isdigit(static_cast<unsigned char>(text_[pos_ - 1]))) {
        return Fail("expected an integer exponent after '^'");
      }
      // An exponent beyond +-64 is no physical unit (and past int would not
      // parse): refused rather than thrown as std::out_of_range (a libFuzzer
      // find, tests/fuzz/corpus/model_file/crash-exponent-out-of-range).
      int exponent = 0;
      const char* first = text_.data() + start;
      if (*first == '+') ++first;
      const auto [end, error] =
          std::from_chars(first, text_.data() + pos_, exponent);
      if (error != std::errc() || end != text_.data() + pos_ || exponent > 64 ||
          exponent < -64) {
        return Fail("exponent " +
                    std::string(text_.substr(start, pos_ - start)) +
                    " out of range (at most 64 in magnitude)");
      }
      // Nested powers, ((m^64)^64)^64..., would overflow the exponents (a
      // libFuzzer find): refused past 64 as well.
      const Dimension& d = base->dimension;
      for (const int e :
           {d.length, d.mass, d.time, d.temperature, base->angle}) {
        if (std::abs(static_cast<long long>(e) * exponent) > 64)
          return Fail("the exponents grow beyond 64 in magnitude");
      }
      base->to_si = std::pow(base->to_si, exponent);
      base->dimension = base->dimension.Power(exponent);
      base->angle *= exponent;
    }
    return base;
  }

  std::optional<Unit> Atom() {
    SkipSpace();
    if (pos_ >= text_.size()) return Fail("expected a unit");
    const char c = text_[pos_];
    if (c == '(') {
      ++pos_;
      auto inner = Expression();
      if (!inner) return std::nullopt;
      SkipSpace();
      if (pos_ >= text_.size() || text_[pos_] != ')')
        return Fail("expected ')'");
      ++pos_;
      return inner;
    }
    if (c == '1') {
      ++pos_;
      return Unit{};
    }
    if (c == '-' || c == '%') {
      ++pos_;
      return UnitTable().at(std::string(1, c));
    }
    const size_t start = pos_;
    while (pos_ < text_.size() &&
           (std::isalpha(static_cast<unsigned char>(text_[pos_])) ||
            text_[pos_] == '_')) {
      ++pos_;
    }
    if (pos_ == start) return Fail("unexpected '" + std::string(1, c) + "'");
    const std::string name(text_.substr(start, pos_ - start));
    const auto it = UnitTable().find(name);
    if (it == UnitTable().end()) {
      pos_ = start;
      return Fail("unknown unit '" + name +
                  "' (known: m ft in km nmi kg slug lbm s min h K N lbf "
                  "Pa hPa psf psi rad deg kt mph g Hz rpm -)");
    }
    return it->second;
  }

  void SkipSpace() {
    while (pos_ < text_.size() &&
           std::isspace(static_cast<unsigned char>(text_[pos_])))
      ++pos_;
  }

  std::optional<Unit> Fail(const std::string& message) {
    if (why_)
      *why_ = "column " + std::to_string(pos_ + 1) + " of unit '" +
              std::string(text_) + "': " + message;
    return std::nullopt;
  }

  std::string_view text_;
  std::string* why_;
  size_t pos_ = 0;
};

}  // namespace

std::optional<Unit> ParseUnit(std::string_view text, std::string* why) {
  return UnitParser(text, why).Parse();
}

}  // namespace flightid

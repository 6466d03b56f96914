// Reference tests against published modal values, printing the agreement per
// value (in the spirit of Ceres' NIST tests: the number of agreeing digits is
// reported, not only pass/fail).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "flightid/modes/aircraft_modes.h"
#include "flightid/report/mode_report.h"
#include "test_util.h"

namespace flightid {
namespace {

// NASA CR-2144 and CR-96008 print their modal values to 3 significant digits,
// computed from derivatives that are themselves printed to 3 digits; the
// equations of datasets/reference/*/README reproduce them within about 2 % (the
// project's issue #2 asks for 2.5 %: the printed-derivative rounding alone
// moves lightly damped roots by that much).
constexpr double kPublishedTolerance = 0.025;

void CheckPublished(const std::string& table) {
  const AircraftModes modes = AnalyzeAircraftModes(
      ReadAircraftTable(testing::SourcePath(table)), "native");
  int checked = 0;
  for (const auto& mm : modes.models) {
    for (const auto& c : mm.comparisons) {
      ASSERT_TRUE(c.Available()) << c.mode << " not found in " << table;
      std::printf(
          "  %-14s %-22s published %-9.4g computed %-10.5g %+6.2f %%  %.1f "
          "digits\n",
          c.mode.c_str(), c.quantity.c_str(), c.published, c.computed,
          100 * c.RelativeError(), AgreeingDigits(c.computed, c.published));
      EXPECT_LT(std::abs(c.RelativeError()), kPublishedTolerance)
          << table << " line " << c.line << ": " << c.mode << "." << c.quantity;
      ++checked;
    }
  }
  EXPECT_GT(checked, 0);
}

TEST(ReferenceModes, Nt33aCr2144EveryPublishedValue) {
  CheckPublished("datasets/reference/cr2144/nt33a_fc1_cr2144.csv");
}

TEST(ReferenceModes, A7aTeperEveryPublishedValue) {
  CheckPublished("datasets/reference/teper-cr96008/a7a_fc1_teper.csv");
}

// The A-4D example (issue #2). Its printed results are 3-4 digit roundings of
// hand computations; the tolerances say which digit is checked.
class A4dApproximations : public ::testing::Test {
 protected:
  void SetUp() override {
    const AircraftData a = ReadAircraftTable(
        testing::SourcePath("datasets/aircraft/a4d/derivatives.csv"));
    approximations = LongitudinalApproximations(
        a.condition, *ApproximationLongitudinalSet(a));
  }
  const ModeCharacteristics& Root(const std::string& name) {
    for (const auto& a : approximations) {
      if (a.name == name) return a.roots.at(0);
    }
    throw std::runtime_error("no approximation " + name);
  }
  static void Report(const char* what, double computed, double published) {
    std::printf("  %-34s published %-9.4g computed %-10.5g %.1f digits\n", what,
                published, computed, AgreeingDigits(computed, published));
  }
  std::vector<ModeApproximation> approximations;
};

TEST_F(A4dApproximations, TwoStateShortPeriod) {
  const ModeCharacteristics& c = Root("2-state short period");
  Report("short period Re (1/s)", c.eigenvalue.real(), -1.118);
  Report("short period Im (rad/s)", c.eigenvalue.imag(), 3.547);
  Report("short period wn (rad/s)", c.natural_frequency, 3.719);
  Report("short period zeta", c.damping_ratio, 0.301);
  // The printed roots are those of the example's rounded intermediate values
  // (Za/V = -0.8185,
  // ...); from the printed inputs the exact roots differ by up to 0.3 % (Re:
  // -1.1212 vs -1.118), so 4-digit agreement is not available: 0.5 % (2-3
  // digits) is checked.
  EXPECT_NEAR(c.eigenvalue.real(), -1.118, 0.005 * 1.118);
  EXPECT_NEAR(c.eigenvalue.imag(), 3.547, 0.005 * 3.547);
  EXPECT_NEAR(c.natural_frequency, 3.719, 0.005 * 3.719);
  EXPECT_NEAR(c.damping_ratio, 0.301, 0.0005);  // printed to 3 decimals
}

TEST_F(A4dApproximations, CrudeShortPeriod) {
  const ModeCharacteristics& c = Root("crude short period (sqrt(-Ma))");
  Report("crude wn (rad/s)", c.natural_frequency, 3.60);
  Report("crude zeta", c.damping_ratio, 0.198);
  EXPECT_NEAR(c.natural_frequency, 3.60, 0.005);  // printed to 2 decimals
  EXPECT_NEAR(c.damping_ratio, 0.198, 0.0005);    // printed to 3 decimals
}

TEST_F(A4dApproximations, TwoStatePhugoidAndLanchester) {
  const ModeCharacteristics& c = Root("2-state phugoid");
  Report("phugoid Re (1/s)", c.eigenvalue.real(), -0.0065);
  Report("phugoid wn (rad/s)", c.natural_frequency, 0.0726);
  Report("phugoid zeta", c.damping_ratio, 0.0888);
  // Re = Xu/2 = -0.00645 exactly: it sits on the rounding edge of the printed
  // -0.0065, so one unit of the last printed digit is allowed.
  EXPECT_NEAR(c.eigenvalue.real(), -0.0065, 0.0001);
  EXPECT_NEAR(c.natural_frequency, 0.0726, 0.00005);
  EXPECT_NEAR(c.damping_ratio, 0.0888, 0.00005);
  // The example prints Im = 0.0732, which cannot be: |Im| <= wn = 0.0726 for
  // any root. Its own wn and zeta give wn sqrt(1 - zeta^2) = 0.07231; that is
  // what is checked (4 decimals).
  Report("phugoid Im (rad/s) [printed 0.0732]", c.eigenvalue.imag(),
         0.0726 * std::sqrt(1 - 0.0888 * 0.0888));
  EXPECT_NEAR(c.eigenvalue.imag(), 0.0726 * std::sqrt(1 - 0.0888 * 0.0888),
              0.00005);
  const ModeCharacteristics& l = Root("Lanchester phugoid");
  Report("Lanchester wn (rad/s)", l.natural_frequency, 0.071);
  EXPECT_NEAR(l.natural_frequency, 0.071,
              0.001);  // printed "≈ 0.071": one unit of the last digit
  EXPECT_DOUBLE_EQ(l.damping_ratio, 0.0);
}

}  // namespace
}  // namespace flightid

#include "flightid/modes/aircraft_modes.h"

#include <gtest/gtest.h>

#include <cmath>

#include "test_util.h"

namespace flightid {
namespace {

// Changing the axes is an exact similarity transform: the modes must not move.
TEST(AircraftModes, AxesDoNotChangeTheModes) {
  const AircraftData a = ReadAircraftTable(
      testing::SourcePath("datasets/aircraft/a7a/derivatives.csv"));
  const AircraftModes native = AnalyzeAircraftModes(a, "native");
  const AircraftModes stab = AnalyzeAircraftModes(a, "stability");
  ASSERT_EQ(native.models.size(), 2u);
  ASSERT_EQ(stab.models.size(), 2u);
  for (size_t i = 0; i < native.models.size(); ++i) {
    const auto& n = native.models[i].analysis.modes;
    const auto& s = stab.models[i].analysis.modes;
    ASSERT_EQ(n.size(), s.size());
    for (size_t k = 0; k < n.size(); ++k) {
      EXPECT_EQ(n[k].kind, s[k].kind);
      EXPECT_NEAR(std::abs(n[k].characteristics.eigenvalue -
                           s[k].characteristics.eigenvalue),
                  0.0, 1e-10);
    }
  }
  EXPECT_EQ(stab.models[0].model.states[1].name, "alpha");
}

TEST(AircraftModes, ComparisonsCarryTheTableLine) {
  const AircraftData a = ReadAircraftTable(
      testing::SourcePath("datasets/aircraft/nt33a/derivatives.csv"));
  const AircraftModes m = AnalyzeAircraftModes(a, "native");
  int compared = 0;
  for (const auto& mm : m.models) {
    for (const auto& c : mm.comparisons) {
      EXPECT_GT(c.line, 0);
      EXPECT_TRUE(c.Available()) << c.mode << "." << c.quantity;
      ++compared;
    }
  }
  EXPECT_EQ(compared, 9);
}

}  // namespace
}  // namespace flightid

#include "flightid/report/mode_report.h"

#include <gtest/gtest.h>

#include <cmath>

#include "flightid/core/format.h"
#include "test_util.h"

namespace flightid {
namespace {

TEST(ModeReport, NumbersAndDigits) {
  EXPECT_EQ(FormatSignificant(1.23456), "1.235");
  EXPECT_EQ(FormatSignificant(-0.0), "0");
  EXPECT_EQ(FormatSignificant(NAN), "-");
  EXPECT_EQ(FormatSignificant(INFINITY), "inf");
  EXPECT_NEAR(AgreeingDigits(1.001, 1.0), 3.0, 1e-9);
  EXPECT_EQ(AgreeingDigits(2.0, 2.0), 16.0);
  EXPECT_EQ(FormatEigenvalue(Characterize({-1.0, 2.0})), "-1 ± 2j");
}

TEST(ModeReport, TextHasUnitsInEveryHeaderAndThePublishedColumn) {
  const AircraftModes m = AnalyzeAircraftModes(
      ReadAircraftTable(
          testing::SourcePath("datasets/aircraft/nt33a/derivatives.csv")),
      "native");
  const std::string text = FormatModesText(m, {});
  for (const char* s :
       {"eigenvalue (1/s)", "wn (rad/s)", "zeta (-)", "period (s)", "tau (s)",
        "short period", "phugoid", "Dutch roll", "roll", "spiral",
        "2-state short period", "Lanchester phugoid", "published",
        "Table II-4 (published)", "short period wn (rad/s)"}) {
    EXPECT_NE(text.find(s), std::string::npos) << s;
  }
  const std::string json = FormatModesJson(m, {});
  EXPECT_EQ(json.front(), '{');
  for (const char* s :
       {"\"natural_frequency_rad_per_s\"", "\"eigenvector\"", "\"published\"",
        "\"approximations\"", "\"phase_deg\""}) {
    EXPECT_NE(json.find(s), std::string::npos) << s;
  }
}

}  // namespace
}  // namespace flightid

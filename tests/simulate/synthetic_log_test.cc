#include "flightid/simulate/synthetic_log.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "flightid/core/error.h"
#include "test_util.h"

namespace flightid {
namespace {

// The bundled flights regenerate byte for byte with the command their truth
// file names (seed 2026), so every log in datasets/flights is reproducible.
TEST(SyntheticLog, BundledFlightsRegenerateIdentically) {
  for (const char* flight :
       {"nt33a-longitudinal-3211", "nt33a-lateral-doublets",
        "nt33a-longitudinal-multisine"}) {
    const std::string dir = "datasets/flights/" + std::string(flight) + "/";
    const ManeuverSpec m = ReadManeuverFile(
        dir + "maneuver.yaml");  // relative paths as in the README
    const SyntheticLog log = GenerateSyntheticLog(m, 2026);
    EXPECT_TRUE(log.csv ==
                testing::ReadFile(testing::SourcePath(dir + "log.csv")))
        << flight << ": log.csv differs";
    EXPECT_TRUE(log.truth ==
                testing::ReadFile(testing::SourcePath(dir + "log.truth.csv")))
        << flight << ": truth differs";
  }
}

TEST(SyntheticLog, SeedChangesTheNoiseOnly) {
  const ManeuverSpec m =
      ReadManeuverFile("datasets/flights/nt33a-lateral-doublets/maneuver.yaml");
  const SyntheticLog a = GenerateSyntheticLog(m, 1),
                     b = GenerateSyntheticLog(m, 2);
  EXPECT_NE(a.csv, b.csv);
  EXPECT_EQ(a.samples, b.samples);
  EXPECT_EQ(a.csv.substr(0, a.csv.find('\n')),
            b.csv.substr(0, b.csv.find('\n')));  // same header
}

TEST(SyntheticLog, UnknownChannelIsAnInputError) {
  ManeuverSpec m =
      ReadManeuverFile("datasets/flights/nt33a-lateral-doublets/maneuver.yaml");
  m.channels.push_back({"alpha", "alpha_deg", "deg", 0.0174, 0.0, 0.0});
  EXPECT_THROW(GenerateSyntheticLog(m, 1), InputError);
}

}  // namespace
}  // namespace flightid

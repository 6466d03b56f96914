#include "flightid/identify/experiment.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "flightid/core/error.h"
#include "test_util.h"

namespace flightid {
namespace {

std::string Dir() { return ::testing::TempDir(); }

void Write(const std::string& name, const std::string& text) {
  std::ofstream(Dir() + name) << text;
}

std::string ModelPath() {
  return testing::SourcePath("datasets/models/short_period_bias.yaml");
}

std::string Experiment(const std::string& channels,
                       const std::string& extra = "") {
  return "model: " + ModelPath() +
         "\ntime: t\ndata:\n  - {name: a, file: log.csv}\nchannels:\n" +
         channels + "fit:\n  outputs: [alpha, q]\n" + extra;
}

std::string ErrorOf(const std::string& log, const std::string& experiment) {
  Write("log.csv", log);
  Write("exp.yaml", experiment);
  try {
    LoadExperiment(Dir() + "exp.yaml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

const char* kChannels =
    "  alpha: {column: aoa_deg, unit: deg}\n  q: q\n  de: {expression: \"(el + "
    "er)/2\", unit: deg}\n";

TEST(Experiment, UnitsDerivedChannelsAndShifts) {
  Write("log.csv",
        "t,aoa_deg,q,el,er\n0,2,0.1,1,3\n0.1,4,0.2,2,4\n0.2,6,0.3,3,5\n0.3,8,0."
        "4,4,6\n");
  Write("exp.yaml",
        Experiment("  alpha: {column: aoa_deg, unit: deg}\n  q: {column: q, "
                   "shift: 0.1}\n"
                   "  de: {expression: \"(el + er)/2\", unit: deg}\n"));
  const flightid::Experiment e = LoadExperiment(Dir() + "exp.yaml");
  ASSERT_EQ(e.segments.size(), 1u);
  const Segment& s = e.segments[0];
  const double deg = 3.14159265358979323846 / 180;
  EXPECT_NEAR(s.measured(1, 0), 4 * deg, 1e-15);  // alpha in rad
  EXPECT_NEAR(s.inputs(2, 0), 4 * deg, 1e-15);    // (3 + 5)/2 deg
  EXPECT_NEAR(s.measured(2, 1), 0.2, 1e-12);      // q moved 0.1 s later
  EXPECT_NEAR(s.dt, 0.1, 1e-12);
  EXPECT_NEAR(s.initial_state[0], 2 * deg, 1e-15);  // first sample of alpha
  EXPECT_FALSE(s.initial_state_free[0]);
  EXPECT_EQ(s.first_row_line, 2);
  EXPECT_NE(DescribeExperiment(e).find("dt 0.1 s (10 Hz)"), std::string::npos)
      << DescribeExperiment(e);
}

TEST(Experiment, SamplingAndChannelErrorsNameTheRows) {
  const std::string exp = Experiment(kChannels);
  EXPECT_EQ(ErrorOf("t,aoa_deg,q,el,er\n0,1,1,1,1\n0.1,1,1,1,1\n0.1,1,1,1,1\n0."
                    "3,1,1,1,1\n",
                    exp),
            Dir() +
                "log.csv:4: time does not increase (duplicate or decreasing "
                "stamps) on lines 4");
  EXPECT_EQ(
      ErrorOf("t,aoa_deg,q,el,er\n0,1,1,1,1\n0.1,1,1,1,1\n0.2,1,1,1,1\n0.31,1,"
              "1,1,1\n0.4,1,1,1,1\n",
              exp)
          .substr(0, 60),
      (Dir() + "log.csv:5: irregular sampling (step differs from the median")
          .substr(0, 60));
  EXPECT_NE(ErrorOf("t,aoa_deg,q,el,er\n0,1,1,1,1\n0.1,1,1,1,1\n0.2,1,1,1,1\n0."
                    "9,1,1,1,1\n",
                    exp)
                .find("gap in the sampling"),
            std::string::npos);
  EXPECT_EQ(
      ErrorOf("t,aoa_deg,q,el,er\n0,1,1,1,1\n0.1,nan,1,1,1\n0.2,1,1,1,1\n",
              exp),
      Dir() +
          "log.csv:3: channel alpha has missing or non-finite samples on lines "
          "3");
  EXPECT_EQ(
      ErrorOf("t,aoa,q,el,er\n0,1,1,1,1\n0.1,1,1,1,1\n0.2,1,1,1,1\n", exp),
      Dir() + "exp.yaml:6: channel alpha: no column 'aoa_deg' in " + Dir() +
          "log.csv");
  EXPECT_EQ(ErrorOf("t,aoa_deg,q,el,er\n0,1,1,1,1\n0.1,1,1,1,1\n0.2,1,1,1,1\n",
                    Experiment(std::string(kChannels) + "  beta: b\n")),
            Dir() +
                "exp.yaml:9: channel 'beta' is not a state, input or output of "
                "the model");
  EXPECT_EQ(
      ErrorOf("t,aoa_deg,q,el,er\n0,1,1,1,1\n0.1,1,1,1,1\n0.2,1,1,1,1\n",
              Experiment(kChannels).replace(
                  Experiment(kChannels).find("[alpha, q]"), 10, "[alpha, r]")),
      Dir() +
          "exp.yaml:10: fit output 'r' is not an output of the model (did you "
          "mean 'q'?)");
  EXPECT_NE(ErrorOf("t,aoa_deg,q,el,er\n0,1,1,1,1\n0.1,1,1,1,1\n",
                    Experiment(kChannels))
                .find("has 2 samples in its window; the fit needs at least 3"),
            std::string::npos);
}

TEST(Experiment, ResamplingOnlyOnRequestAndStated) {
  Write("log.csv",
        "t,aoa_deg,q,el,er\n0,0,0,0,0\n0.1,1,1,1,1\n0.25,2,2,2,2\n0.3,3,3,3,"
        "3\n0.4,4,4,4,4\n");
  Write("exp.yaml", Experiment(kChannels, "  resample_hz: 20\n"));
  const flightid::Experiment e = LoadExperiment(Dir() + "exp.yaml");
  EXPECT_EQ(e.segments[0].samples(), 9);  // 0 .. 0.4 s at 0.05 s
  EXPECT_NEAR(e.segments[0].measured(3, 1), 1.0 + (0.15 - 0.1) / 0.15,
              1e-12);  // linear between 0.1 and 0.25
  ASSERT_FALSE(e.notes.empty());
  EXPECT_NE(e.notes[0].find("linear interpolation"), std::string::npos);
}

}  // namespace
}  // namespace flightid

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "command.h"
#include "commands.h"
#include "test_util.h"

namespace flightid::apps {
namespace {

TEST(FitCommand, WritesTheThreeOutputsAndTheReport) {
  const std::string out = ::testing::TempDir() + "fit_cmd_ok";
  std::filesystem::remove_all(out);
  std::ostringstream o, e;
  FitCommand fit;
  fit.experiment =
      testing::SourcePath("datasets/experiments/nt33a-lateral/experiment.yaml");
  fit.out = out;
  fit.quiet = true;
  fit.report = true;
  const int code = RunFit(fit, o, e);
  EXPECT_EQ(code, kExitOk) << e.str();
  for (const char* f : {"estimates.csv", "fit.json", "timehistories.csv",
                        "report.html", "report.md"}) {
    EXPECT_TRUE(std::filesystem::exists(out + "/" + f)) << f;
  }
  EXPECT_EQ(testing::ReadFile(out + "/estimates.csv")
                .rfind("name,kind,segment,value,unit,standard_error", 0),
            0u);
}

// Bad input: one message naming the file and line, exit 2, no output folder,
// input untouched.
TEST(FitCommand, BadExperimentLosesNothing) {
  const std::string dir = ::testing::TempDir() + "fit_cmd_bad/";
  std::filesystem::create_directories(dir);
  const std::string exp = dir + "exp.yaml";
  const std::string text =
      "model: " +
      testing::SourcePath("datasets/models/short_period_bias.yaml") +
      "\ndata: [log.csv]\nfit: {outputs: [alpha, qq]}\n";
  std::ofstream(exp) << text;
  std::ofstream(dir + "log.csv")
      << "time,alpha,q,de\n0,0,0,0\n0.1,0,0,0\n0.2,0,0,0\n";
  const std::string out = dir + "out";
  std::ostringstream o, e;
  FitCommand fit;
  fit.experiment = exp;
  fit.out = out;
  EXPECT_EQ(RunFit(fit, o, e), kExitBadInput);
  EXPECT_EQ(e.str(), "flightid fit: " + exp +
                         ":3: fit output 'qq' is not an output of the model "
                         "(did you mean 'q'?)\n");
  EXPECT_FALSE(std::filesystem::exists(out));
  EXPECT_EQ(testing::ReadFile(exp), text);
}

TEST(CheckCommand, DescribesTheBundledExperiment) {
  std::ostringstream o, e;
  EXPECT_EQ(
      RunCheck(testing::SourcePath(
                   "datasets/experiments/nt33a-longitudinal/experiment.yaml"),
               o, e),
      kExitOk)
      << e.str();
  EXPECT_NE(o.str().find("1501 samples"), std::string::npos) << o.str();
  EXPECT_NE(o.str().find("Mwdot      fixed"), std::string::npos) << o.str();
}

}  // namespace
}  // namespace flightid::apps

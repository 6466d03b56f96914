// `flightid init` and `flightid check` as commands: what they print, their
// exit codes, and that init never replaces an experiment file.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "command.h"
#include "commands.h"
#include "test_util.h"

namespace flightid::apps {
namespace {

std::string Folder(const std::string& name) {
  const std::string dir = ::testing::TempDir() + "init_cmd_" + name + "/";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

TEST(InitCommand, WritesAnExperimentThatChecksAndSaysHowToFitIt) {
  const std::string dir = Folder("ok");
  const std::string log = dir + "flight.csv";
  std::filesystem::copy_file(
      testing::SourcePath("datasets/flights/nt33a-lateral-doublets/log.csv"),
      log);
  std::ostringstream o, e;
  InitCommand c;
  c.logs = log;
  c.model =
      testing::SourcePath("datasets/models/nt33a_lateral_body_primed.yaml");
  ASSERT_EQ(RunInit(c, o, e), kExitOk) << e.str() << o.str();
  const std::string experiment = dir + "flight.experiment.yaml";
  EXPECT_NE(o.str().find("wrote " + experiment), std::string::npos);
  EXPECT_NE(o.str().find("ok: the experiment loads (1 segment); fit it with: "
                         "flightid fit " +
                         experiment + " --out=DIR"),
            std::string::npos)
      << o.str();
  std::ostringstream o2, e2;
  EXPECT_EQ(RunCheck(experiment, o2, e2), kExitOk) << e2.str();
  EXPECT_NE(o2.str().find("next: flightid fit " + experiment + " --out=DIR"),
            std::string::npos);
  // A second init does not replace the (possibly edited) file.
  const std::string before = testing::ReadFile(experiment);
  std::ostringstream o3, e3;
  EXPECT_EQ(RunInit(c, o3, e3), kExitBadInput);
  EXPECT_NE(e3.str().find("exists; flightid init does not replace it"),
            std::string::npos);
  EXPECT_EQ(testing::ReadFile(experiment), before);
}

TEST(InitCommand, AnIncompleteExperimentExitsOneWithTheLineToEdit) {
  const std::string dir = Folder("incomplete");
  const std::string log = dir + "flight.csv";
  std::ofstream(log) << "t,alpha_deg,q_dps\n0,0,0\n0.1,0,0\n0.2,0,0\n0.3,0,0\n";
  std::ostringstream o, e;
  InitCommand c;
  c.logs = log;
  c.model = testing::SourcePath("datasets/models/short_period_bias.yaml");
  EXPECT_EQ(RunInit(c, o, e), kExitFailure) << e.str();
  EXPECT_NE(o.str().find("next: " + dir +
                         "flight.experiment.yaml: line 10: input de (rad) has "
                         "no column"),
            std::string::npos)
      << o.str();
}

TEST(CheckCommand, AnErrorSaysWhichLineToEditNext) {
  std::ostringstream o, e;
  const std::string bad =
      testing::SourcePath("tests/data/bad/model_unknown_symbol.yaml");
  EXPECT_EQ(RunCheck(bad, o, e), kExitBadInput);
  EXPECT_EQ(e.str(), "flightid check: " + bad +
                         ":23:33: unknown symbol 'Mqq' (did you mean 'Mq'?)\n");
  EXPECT_EQ(o.str(), "next: edit " + bad +
                         " line 23, column 33 as the message says, then "
                         "flightid check " +
                         bad + " again\n");
}

}  // namespace
}  // namespace flightid::apps

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "command.h"
#include "command_runner.h"
#include "commands.h"
#include "test_util.h"

namespace flightid::apps {
namespace {

using testing::Ran;

Ran RunModesCommand(const ModesCommand& o) {
  return testing::RunCommand(RunModes, o);
}

std::string Temp(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

TEST(ModesCommand, PrintsTheBundledAircraft) {
  ModesCommand o;
  o.model = testing::SourcePath("datasets/aircraft/nt33a/derivatives.csv");
  const Ran r = RunModesCommand(o);
  EXPECT_EQ(r.code, kExitOk) << r.err;
  EXPECT_NE(r.out.find("short period"), std::string::npos);
  EXPECT_TRUE(r.err.empty());
  o.json = true;
  o.axes = "stability";
  const Ran j = RunModesCommand(o);
  EXPECT_EQ(j.code, kExitOk);
  EXPECT_EQ(j.out.front(), '{');
  EXPECT_NE(j.out.find("\"alpha\""), std::string::npos);
}

TEST(ModesCommand, StateSpaceFile) {
  // The NT-33A lateral model as another tool would export it (per-second units,
  // SI).
  ModesCommand o;
  o.model = Temp("lat.csv",
                 "states,beta,p,r,phi\nA,-0.125,0.0384,-0.999,0.1411\nA,-5.49,-"
                 "2.03,0.641,0\n"
                 "A,0.667,-0.116,-0.207,0\nA,0,1,0.0384,0\n");
  const Ran r = RunModesCommand(o);
  EXPECT_EQ(r.code, kExitOk) << r.err;
  EXPECT_NE(r.out.find("Dutch roll"), std::string::npos) << r.out;
  o.axes = "body";
  EXPECT_EQ(RunModesCommand(o).code, kExitBadInput);
}

TEST(ModesCommand, BadInputIsOneMessageAndExitCode2) {
  ModesCommand o;
  EXPECT_EQ(RunModesCommand(o).code, kExitBadInput);
  o.model = Temp("typo.csv", "name,value,unit\nV,100,m/s\nMalpa,-3,1/s^2\n");
  const Ran r = RunModesCommand(o);
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_NE(
      r.err.find("typo.csv:3:1: unknown name 'Malpa' (did you mean 'Malpha'?)"),
      std::string::npos)
      << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1);
  EXPECT_TRUE(r.out.empty());
  o.model = "/nonexistent/table.csv";
  EXPECT_EQ(RunModesCommand(o).code, kExitBadInput);
  o.model = testing::SourcePath("datasets/aircraft/nt33a/derivatives.csv");
  o.axes = "wind";
  EXPECT_EQ(RunModesCommand(o).code, kExitBadInput);
}

}  // namespace
}  // namespace flightid::apps

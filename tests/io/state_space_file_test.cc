#include "flightid/io/state_space_file.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

#include "flightid/core/error.h"
#include "test_util.h"

namespace flightid::io {
namespace {

std::string Write(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

TEST(StateSpaceFile, ReadsAndConvertsToSi) {
  const std::string path =
      Write("ss.csv",
            "# exported\nstates,u,theta\nstate_units,ft/s,deg\ninputs,de\n"
            "input_units,deg\nA,-0.04,-32.2\nA,0.001,0\nB,0.5\nB,0\n");
  EXPECT_TRUE(LooksLikeStateSpaceFile(path));
  const StateSpaceModel m = ReadStateSpaceFile(path);
  ASSERT_EQ(m.num_states(), 2);
  const double ft = 0.3048, deg = 3.14159265358979323846 / 180.0;
  // u' [m/s^2] = A00 u + A01 (ft/s per deg) * theta: scale ft/deg.
  EXPECT_DOUBLE_EQ(m.A(0, 0), -0.04);
  EXPECT_DOUBLE_EQ(m.A(0, 1), -32.2 * ft / deg);
  EXPECT_DOUBLE_EQ(m.A(1, 0), 0.001 * deg / ft);
  EXPECT_DOUBLE_EQ(m.B(0, 0), 0.5 * ft / deg);
  EXPECT_EQ(m.states[1].unit, "rad");
}

TEST(StateSpaceFile, ErrorsNameTheLine) {
  const std::string path = Write("bad.csv", "states,a,b\nA,1,2\nA,1,x\n");
  try {
    ReadStateSpaceFile(path);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(
        std::string(e.what()).find("bad.csv:3:5: 'x' in row A is not a number"),
        std::string::npos)
        << e.what();
  }
  EXPECT_THROW(ReadStateSpaceFile(Write("short.csv", "states,a,b\nA,1,2\n")),
               InputError);
  EXPECT_THROW(ReadStateSpaceFile(Write("wide.csv", "states,a\nA,1,2\n")),
               InputError);
  EXPECT_FALSE(
      LooksLikeStateSpaceFile(Write("table.csv", "name,value,unit\n")));
}

// /dev/zero has no line end: read line by line it would grow one line until
// memory runs out.
TEST(StateSpaceFile, RefusesDevices) {
  EXPECT_FALSE(LooksLikeStateSpaceFile("/dev/zero"));
  EXPECT_EQ(
      testing::MessageOf<InputError>([] { ReadStateSpaceFile("/dev/zero"); }),
      "/dev/zero: not a regular file (a character device); flightid "
      "reads its inputs only from regular files");
}

}  // namespace
}  // namespace flightid::io

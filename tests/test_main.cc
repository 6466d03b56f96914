// Test main: starts glog and fixes the random seed, so every synthetic-data
// test is reproducible (COLMAP's seeded test main). The seed can be overridden
// with FLIGHTID_TEST_SEED.
#include <glog/logging.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

#include "test_util.h"

namespace flightid::testing {
unsigned Seed() {
  const char* s = std::getenv("FLIGHTID_TEST_SEED");
  return s ? static_cast<unsigned>(std::strtoul(s, nullptr, 10)) : 20261213u;
}
std::string SourcePath(const std::string& relative) {
  // ctest sets FLIGHTID_SOURCE_DIR; a test binary run by hand uses the tree it
  // was built from.
  const char* root = std::getenv("FLIGHTID_SOURCE_DIR");
  return std::string(root ? root : FLIGHTID_DEFAULT_SOURCE_DIR) + "/" +
         relative;
}
std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}
std::string SharedPath(const std::string& relative) {
  return SourcePath("../shared/" + relative);
}
}  // namespace flightid::testing

int main(int argc, char** argv) {
  FLAGS_logtostderr = true;
  google::InitGoogleLogging(argv[0]);
  ::testing::InitGoogleTest(&argc, argv);
  std::srand(flightid::testing::Seed());
  return RUN_ALL_TESTS();
}

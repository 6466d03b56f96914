#include "flightid/core/atomic_file.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "flightid/core/error.h"
#include "test_util.h"

namespace flightid {
namespace {

TEST(AtomicFile, WritesAllFilesAndCreatesTheFolder) {
  const std::string dir = ::testing::TempDir() + "atomic_ok/sub";
  std::filesystem::remove_all(dir);
  WriteFilesAtomically({{dir + "/a.csv", "a\n"}, {dir + "/b.json", "{}\n"}});
  EXPECT_EQ(testing::ReadFile(dir + "/a.csv"), "a\n");
  EXPECT_EQ(testing::ReadFile(dir + "/b.json"), "{}\n");
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    EXPECT_EQ(entry.path().string().find(".tmp-"), std::string::npos)
        << entry.path();
  }
}

// When one file cannot be written, none is replaced and no temporary is left.
TEST(AtomicFile, AFailureReplacesNothing) {
  const std::string dir = ::testing::TempDir() + "atomic_fail";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir + "/is_a_folder");
  { std::ofstream(dir + "/a.csv") << "old\n"; }
  EXPECT_THROW(WriteFilesAtomically(
                   {{dir + "/a.csv", "new\n"}, {dir + "/is_a_folder", "x"}}),
               InputError);
  EXPECT_EQ(testing::ReadFile(dir + "/a.csv"), "old\n");
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    (void)entry;
    ++files;
  }
  EXPECT_EQ(files, 2);  // a.csv and is_a_folder: no temporaries
}

}  // namespace
}  // namespace flightid

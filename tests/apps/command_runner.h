// Running a `flightid` command in C++ (apps/commands.h) and looking at what
// it did: its exit code, what it printed, the folders it wrote.
#pragma once

#include <unistd.h>

#include <filesystem>
#include <sstream>
#include <string>

#include "test_util.h"

namespace flightid::testing {

struct Ran {
  int code = -1;
  std::string out, err;
};

// run(options, out, err) -> exit code, as every RunXxx of commands.h.
template <typename Run, typename Options>
Ran RunCommand(Run run, const Options& options) {
  std::ostringstream out, err;
  const int code = run(options, out, err);
  return {code, out.str(), err.str()};
}

// An empty folder `name` under the test's temporary directory.
inline std::string FreshFolder(const std::string& name) {
  const std::string path = ::testing::TempDir() + name;
  std::filesystem::remove_all(path);
  std::filesystem::create_directories(path);
  return path;
}

// Whether `text` has exactly one line (the README's "one message").
inline bool IsOneLine(const std::string& text) {
  return !text.empty() && text.find('\n') == text.size() - 1;
}

// The process's working directory changed for the scope (the tests run
// from the source root; a command must not depend on it).
class ScopedWorkingDirectory {
 public:
  explicit ScopedWorkingDirectory(const std::string& path)
      : previous_(std::filesystem::current_path()) {
    std::filesystem::current_path(path);
  }
  ~ScopedWorkingDirectory() { std::filesystem::current_path(previous_); }
  ScopedWorkingDirectory(const ScopedWorkingDirectory&) = delete;
  ScopedWorkingDirectory& operator=(const ScopedWorkingDirectory&) = delete;

 private:
  std::filesystem::path previous_;
};

}  // namespace flightid::testing

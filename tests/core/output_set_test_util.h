// Helpers of the output-set tests (output_set_test.cc,
// output_set_writers_test.cc): fresh folders, their entries, small files,
// the options of a fit's folder, child processes and a pipe to them, the
// names a set's record lists.
#pragma once

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <set>
#include <string>

#include "flightid/core/output_set.h"
#include "test_util.h"

namespace flightid::output_set_test {

namespace fs = std::filesystem;
using testing::MessageOf;
using testing::ReadFile;

// A fresh folder of this test and process.
inline std::string Fresh(const std::string& name) {
  const std::string dir = ::testing::TempDir() + "output_set_" + name + "_" +
                          std::to_string(::getpid());
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

inline std::set<std::string> Entries(const std::string& dir) {
  std::set<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) {
    names.insert(e.path().filename().string());
  }
  return names;
}

inline void Put(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

inline OutputSetOptions FitOptions() {
  OutputSetOptions o;
  o.command = "fit";
  o.flag = "--out";
  o.earlier_names = {"fit.json",    "estimates.csv", "timehistories.csv",
                     "report.html", "report.md",     "validation.json"};
  return o;
}

inline void WriteSet(
    const std::string& dir,
    const std::vector<std::pair<std::string, std::string>>& files,
    const OutputSetOptions& options = FitOptions()) {
  OutputFolder out(dir, options);
  for (const auto& [name, text] : files) out.Write(name, text);
  out.Commit();
}

// Runs f in a child process; its exit code is f's result.
inline pid_t Child(const std::function<int()>& f) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    int code = 1;
    try {
      code = f();
    } catch (...) {
      code = 99;
    }
    ::_exit(code);
  }
  return pid;
}

inline int Wait(pid_t pid) {
  int status = 0;
  ::waitpid(pid, &status, 0);
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 1000 + WTERMSIG(status);
  return -1;
}

// A pipe for "go on" between a test and its child.
struct Pipe {
  int fds[2];
  Pipe() { EXPECT_EQ(::pipe(fds), 0); }
  ~Pipe() {
    ::close(fds[0]);
    ::close(fds[1]);
  }
  void Send() { EXPECT_EQ(::write(fds[1], "x", 1), 1); }
  bool Receive() {
    char c;
    return ::read(fds[0], &c, 1) == 1;
  }
};

// The set's file names as its record lists them.
inline std::set<std::string> RecordNames(const std::string& dir) {
  std::set<std::string> names;
  for (const auto& f : OpenOutputFolder(dir).files) names.insert(f.name);
  return names;
}

}  // namespace flightid::output_set_test

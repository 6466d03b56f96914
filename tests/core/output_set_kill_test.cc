// The kill test of output sets: tests/core/output_set_writer.cc commits sets
// of four files (one of several MB) into a folder in a loop, and is killed
// with SIGINT or SIGKILL at seeded random moments, 200 times, half of them
// with the two-rename scheme. After each kill the folder must hold a complete
// set of the transaction before the kill or of the one in flight, every file
// with that transaction's exact contents and no file of another set; after a
// SIGINT no temporary of the killed writer is left, and when it had committed
// (so had swept the parent at its start) nothing at all beside the folder.
// About 20 s on two loaded cores (the figure is printed).
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <random>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "flightid/core/error.h"
#include "flightid/core/output_set.h"
#include "output_set_writer.h"
#include "test_util.h"

namespace flightid {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

constexpr long kBigBytes = 3 << 20;

struct Writer {
  pid_t pid = -1;
  int out = -1;  // its stdout
};

Writer Start(const std::string& dir,
             long first,
             bool fallback,
             const std::string& log) {
  int fds[2];
  EXPECT_EQ(::pipe(fds), 0);
  const std::string first_text = std::to_string(first);
  const std::string big = std::to_string(kBigBytes);
  Writer w;
  w.pid = ::fork();
  if (w.pid == 0) {
    ::dup2(fds[1], 1);
    const int err = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (err >= 0) ::dup2(err, 2);
    ::close(fds[0]);
    ::close(fds[1]);
    // No fsync: what a killed process leaves does not depend on it (the page
    // cache outlives the process), and it would make each kill slower.
    const char* args[] = {FLIGHTID_OUTPUT_SET_WRITER,
                          dir.c_str(),
                          first_text.c_str(),
                          big.c_str(),
                          "nosync",
                          fallback ? "fallback" : nullptr,
                          nullptr};
    ::execv(FLIGHTID_OUTPUT_SET_WRITER, const_cast<char* const*>(args));
    ::_exit(127);
  }
  ::close(fds[1]);
  w.out = fds[0];
  return w;
}

// Everything the writer printed until it ended: the numbers it committed.
std::vector<long> Committed(int fd) {
  std::string text;
  char buffer[4096];
  ssize_t n;
  while ((n = ::read(fd, buffer, sizeof buffer)) > 0) text.append(buffer, n);
  ::close(fd);
  std::vector<long> numbers;
  size_t at = 0;
  while ((at = text.find("committed ", at)) != std::string::npos) {
    at += 10;
    numbers.push_back(std::strtol(text.c_str() + at, nullptr, 10));
  }
  return numbers;
}

std::set<std::string> Entries(const std::string& dir) {
  std::set<std::string> names;
  for (const auto& e : fs::directory_iterator(dir))
    names.insert(e.path().filename().string());
  return names;
}

// The transaction whose complete set `dir` holds (0: no folder). Where a
// writer of the two-rename scheme was killed between its renames, the set it
// moved aside (which the next writer puts back) stands for the folder.
long SetIn(const std::string& parent,
           const std::string& dir,
           std::string* why) {
  std::string path = dir;
  if (!fs::exists(dir)) {
    path.clear();
    for (const std::string& e : Entries(parent)) {
      if (e.rfind(".fit.flightid-old-", 0) == 0) path = parent + "/" + e;
    }
    if (path.empty()) return 0;
  }
  try {
    // Sizes checked here, contents (and their SHA-256) by ReadFile below.
    OutputFolderReader reader(path, {"fit.json"});
    const std::string fit = reader.ReadFile("fit.json");
    const long n = std::strtol(fit.c_str() + std::string("transaction ").size(),
                               nullptr, 10);
    std::vector<std::string> names = testing::WriterFileNames(n);
    std::set<std::string> expected(names.begin(), names.end());
    std::set<std::string> listed;
    for (const auto& f : reader.record().files) listed.insert(f.name);
    if (listed != expected) {
      *why = "the record of transaction " + std::to_string(n) +
             " lists other files";
      return -1;
    }
    expected.insert(kOutputSetRecordName);
    if (Entries(path) != expected) {
      *why = "the folder holds files of another set beside transaction " +
             std::to_string(n);
      return -1;
    }
    for (const std::string& name : names) {
      if (reader.ReadFile(name) != testing::WriterFile(n, name, kBigBytes)) {
        *why = name + " is not transaction " + std::to_string(n) + "'s";
        return -1;
      }
    }
    return n;
  } catch (const InputError& e) {
    *why = e.what();
    return -1;
  }
}

TEST(OutputSetKill, EveryKillLeavesTheOldOrTheNewCompleteSet) {
  const auto start = Clock::now();
  const std::string parent =
      ::testing::TempDir() + "output_set_kill_" + std::to_string(::getpid());
  fs::remove_all(parent);
  fs::create_directories(parent);
  const std::string dir = parent + "/fit";
  const std::string log = parent + ".log";

  // How long a writer takes to its first commit and per transaction after
  // it, here and now (it depends on the disk, the load and the build type):
  // the kills are spread uniformly from the writer's start to two
  // transactions after its first commit.
  Writer calibrate = Start(dir, 1, false, log);
  const auto t0 = Clock::now();
  std::vector<double> at;  // seconds from the start to each commit
  char c;
  while (at.size() < 6 && ::read(calibrate.out, &c, 1) == 1) {
    if (c == '\n')
      at.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
  }
  ::kill(calibrate.pid, SIGINT);
  ::waitpid(calibrate.pid, nullptr, 0);
  Committed(calibrate.out);
  ASSERT_EQ(at.size(), 6u) << testing::ReadFile(log);
  const double first_commit = at[0];
  const double per_transaction = (at[5] - at[0]) / 5;
  std::string why;
  long previous = SetIn(parent, dir, &why);
  ASSERT_GT(previous, 0) << why;
  const double window = first_commit + 2 * per_transaction;

  std::mt19937 random(testing::Seed());
  std::uniform_real_distribution<double> delay(0.0, window);
  constexpr int kKills = 200;
  int old_sets = 0, new_sets = 0, left_by_sigkill = 0, aside = 0,
      after_commits = 0;
  for (int i = 0; i < kKills; ++i) {
    const bool fallback = i % 2 == 1;
    const int signal = (random() % 2) ? SIGINT : SIGKILL;
    // Odd transactions write extra.txt, even ones do not.
    const long writer_first = 1000 * (i + 1) + static_cast<long>(random() % 2);
    const double wait = delay(random);
    Writer w = Start(dir, writer_first, fallback, log);
    std::this_thread::sleep_for(std::chrono::duration<double>(wait));
    ::kill(w.pid, signal);
    int status = 0;
    ::waitpid(w.pid, &status, 0);
    const std::vector<long> committed = Committed(w.out);
    ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == signal)
        << "kill " << i << ": the writer ended otherwise (status " << status
        << "): " << testing::ReadFile(log);
    // The folder holds the set before the kill, or the one in flight (it may
    // have been committed without being reported).
    const long before = committed.empty() ? previous : committed.back();
    after_commits += !committed.empty();
    const long next = committed.empty() ? writer_first : committed.back() + 1;
    if (!fs::exists(dir)) ++aside;
    const long now = SetIn(parent, dir, &why);
    ASSERT_GE(now, 0) << "kill " << i << " after " << wait * 1e3
                      << " ms: " << why;
    const bool is_before = now == before;
    ASSERT_TRUE(is_before || now == next)
        << "kill " << i << ": the folder holds transaction " << now
        << ", expected " << before << " or the next";
    (is_before ? old_sets : new_sets)++;
    const std::string mine = "-" + std::to_string(w.pid) + "-";
    std::set<std::string> left = Entries(parent);
    left.erase("fit");
    if (signal == SIGINT) {
      for (const std::string& e : left) {
        EXPECT_EQ(e.find(mine), std::string::npos)
            << "kill " << i << " (SIGINT) left its temporary " << e;
      }
      if (!committed.empty()) {
        EXPECT_TRUE(left.empty())
            << "kill " << i << " (SIGINT, after a commit) left "
            << *left.begin();
      }
    } else if (!left.empty()) {
      ++left_by_sigkill;
    }
    previous = now;
  }
  // The last writer sweeps what the SIGKILLs left and leaves nothing itself.
  Writer last = Start(dir, 1000 * (kKills + 1), false, log);
  for (int n = 0; n < 2 && ::read(last.out, &c, 1) == 1;) n += c == '\n';
  ::kill(last.pid, SIGINT);
  ::waitpid(last.pid, nullptr, 0);
  Committed(last.out);
  EXPECT_EQ(Entries(parent), (std::set<std::string>{"fit"}));
  EXPECT_GT(SetIn(parent, dir, &why), 0) << why;
  fs::remove_all(parent);
  fs::remove(log);
  const double seconds =
      std::chrono::duration<double>(Clock::now() - start).count();
  std::cout << kKills << " kills in " << seconds << " s (first commit after "
            << first_commit * 1e3 << " ms, then one every "
            << per_transaction * 1e3 << " ms; kills within " << window * 1e3
            << " ms of the start, " << after_commits
            << " after the writer's first commit): " << old_sets
            << " left the last committed set, " << new_sets
            << " the set in flight (committed, not yet reported), " << aside
            << " fell between the two renames; " << left_by_sigkill
            << " SIGKILLs left temporaries, swept by the next writer\n";
  // Both outcomes are seen, or the kills did not reach the commit.
  EXPECT_GT(old_sets, 0);
  EXPECT_GT(new_sets, 0);
}

}  // namespace
}  // namespace flightid

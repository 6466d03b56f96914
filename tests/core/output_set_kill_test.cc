// The kill test of output sets: tests/core/output_set_writer.cc commits sets
// of three or four files (one of 2 MB) into a folder in a loop, and is killed
// with SIGINT or SIGKILL at seeded random moments, 200 times: 100 with
// RENAME_EXCHANGE and, at the same time in another folder, 100 with the
// two-rename scheme. After each kill the folder must hold a complete
// set of the transaction before the kill or of the one in flight, every file
// with that transaction's exact contents and no file of another set; after a
// SIGINT no temporary of the killed writer is left, and when it had committed
// (so had swept the parent at its start) nothing at all beside the folder.
// About 20 s of CPU in the Release build (the figures are printed): the 200
// kills run under the label `long`; the default suite runs 40
// (FLIGHTID_OUTPUT_SET_KILLS, the kills of each scheme, default 100).
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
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

constexpr long kBigBytes = 2 << 20;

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

struct KillStudy {
  std::string failure;  // empty: every kill left a complete set
  int kills = 0;
  double first_commit = 0, per_transaction = 0, window = 0;
  int after_commits = 0, old_sets = 0, new_sets = 0, aside = 0;
  int left_by_sigkill = 0;
};

// `kills` kills of writers of parent/fit, with one scheme of commit.
KillStudy Kills(const std::string& parent,
                bool fallback,
                int kills,
                unsigned seed) {
  KillStudy study;
  study.kills = kills;
  fs::remove_all(parent);
  fs::create_directories(parent);
  const std::string dir = parent + "/fit";
  const std::string log = parent + ".log";
  auto fail = [&](const std::string& what) {
    study.failure = what + "; the writer's messages: " + testing::ReadFile(log);
    return study;
  };

  // How long a writer takes to its first commit and per transaction after
  // it, here and now (it depends on the disk, the load and the build type):
  // the kills are spread uniformly from the writer's start to two
  // transactions after its first commit.
  Writer calibrate = Start(dir, 1, fallback, log);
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
  if (at.size() != 6) return fail("the calibration writer did not commit");
  study.first_commit = at[0];
  study.per_transaction = (at[5] - at[0]) / 5;
  study.window = study.first_commit + 2 * study.per_transaction;
  std::string why;
  long previous = SetIn(parent, dir, &why);
  if (previous <= 0) return fail("after the calibration: " + why);

  std::mt19937 random(seed);
  std::uniform_real_distribution<double> delay(0.0, study.window);
  for (int i = 0; i < kills; ++i) {
    const int signal = (random() % 2) ? SIGINT : SIGKILL;
    const char* name = signal == SIGINT ? "SIGINT" : "SIGKILL";
    // Odd transactions write extra.txt, even ones do not.
    const long writer_first = 1000 * (i + 1) + static_cast<long>(random() % 2);
    const double wait = delay(random);
    Writer w = Start(dir, writer_first, fallback, log);
    std::this_thread::sleep_for(std::chrono::duration<double>(wait));
    ::kill(w.pid, signal);
    int status = 0;
    ::waitpid(w.pid, &status, 0);
    const std::vector<long> committed = Committed(w.out);
    const std::string kill = "kill " + std::to_string(i) + " (" + name +
                             " after " + std::to_string(wait * 1e3) + " ms)";
    if (!(WIFSIGNALED(status) && WTERMSIG(status) == signal)) {
      return fail(kill + ": the writer ended otherwise (status " +
                  std::to_string(status) + ")");
    }
    // The folder holds the set before the kill, or the one in flight (it may
    // have been committed without being reported).
    const long before = committed.empty() ? previous : committed.back();
    const long next = committed.empty() ? writer_first : committed.back() + 1;
    study.after_commits += !committed.empty();
    if (!fs::exists(dir)) ++study.aside;
    const long now = SetIn(parent, dir, &why);
    if (now < 0) return fail(kill + ": " + why);
    if (now != before && now != next) {
      return fail(kill + ": the folder holds transaction " +
                  std::to_string(now) + ", expected " + std::to_string(before) +
                  " or " + std::to_string(next));
    }
    (now == before ? study.old_sets : study.new_sets)++;
    const std::string mine = "-" + std::to_string(w.pid) + "-";
    std::set<std::string> left = Entries(parent);
    left.erase("fit");
    if (signal == SIGINT) {
      for (const std::string& e : left) {
        if (e.find(mine) != std::string::npos) {
          return fail(kill + " left its temporary " + e);
        }
      }
      // After a commit the writer had swept the parent at its start.
      if (!committed.empty() && !left.empty()) {
        return fail(kill + ", after a commit, left " + *left.begin());
      }
    } else if (!left.empty()) {
      ++study.left_by_sigkill;
    }
    previous = now;
  }
  // The last writer sweeps what the SIGKILLs left and leaves nothing itself.
  Writer last = Start(dir, 1000 * (kills + 1), fallback, log);
  for (int n = 0; n < 2 && ::read(last.out, &c, 1) == 1;) n += c == '\n';
  ::kill(last.pid, SIGINT);
  ::waitpid(last.pid, nullptr, 0);
  Committed(last.out);
  const std::set<std::string> left = Entries(parent);
  if (left != std::set<std::string>{"fit"}) {
    return fail("the last writer left " + *left.rbegin());
  }
  if (SetIn(parent, dir, &why) <= 0) return fail("at the end: " + why);
  fs::remove_all(parent);
  fs::remove(log);
  return study;
}

// Two studies of 100 kills side by side, one per scheme of commit (the two
// cores each run one; the time of a study is mostly its writers' start and
// the waits before each kill).
TEST(OutputSetKill, EveryKillLeavesTheOldOrTheNewCompleteSet) {
  const auto start = Clock::now();
  const std::string base =
      ::testing::TempDir() + "output_set_kill_" + std::to_string(::getpid());
  const char* env = std::getenv("FLIGHTID_OUTPUT_SET_KILLS");
  const int kills = env ? std::atoi(env) : 100;
  ASSERT_GT(kills, 0);
  KillStudy exchange, fallback;
  std::thread other([&] {
    fallback = Kills(base + "_two_renames", true, kills, testing::Seed() + 1);
  });
  exchange = Kills(base + "_exchange", false, kills, testing::Seed());
  other.join();
  const double seconds =
      std::chrono::duration<double>(Clock::now() - start).count();
  EXPECT_EQ(exchange.failure, "");
  EXPECT_EQ(fallback.failure, "");
  std::cout << 2 * kills << " kills in " << seconds << " s\n";
  for (const auto& [scheme, s] :
       {std::pair<const char*, const KillStudy&>{"exchange", exchange},
        std::pair<const char*, const KillStudy&>{"two renames", fallback}}) {
    std::cout << "  " << scheme << ": " << s.kills << " kills within "
              << s.window * 1e3 << " ms of the writer's start (first commit "
              << s.first_commit * 1e3 << " ms, then one every "
              << s.per_transaction * 1e3 << " ms), " << s.after_commits
              << " after a commit: " << s.old_sets
              << " left the last committed set, " << s.new_sets
              << " the set in flight (committed, not yet reported), " << s.aside
              << " fell between the two renames; " << s.left_by_sigkill
              << " SIGKILLs left temporaries, swept by the next writer\n";
    // Both outcomes are seen, or the kills did not reach the commit. The
    // set in flight is left only by a kill between a commit's rename and its
    // report, a window only some of 100 kills hit; a short run checks the
    // sets alone.
    if (s.failure.empty() && kills >= 100) {
      EXPECT_GT(s.old_sets, 0) << scheme;
      EXPECT_GT(s.new_sets, 0) << scheme;
    }
  }
}

}  // namespace
}  // namespace flightid

// The kill test of `flightid fit --out=DIR` itself (issue 21): the command
// line fits a small experiment (tests/data/bad/support: 40 samples, two
// outputs) into DIR, alternately with and without --report (five files or
// three), and is killed with SIGINT or SIGKILL at seeded random moments. After
// each kill DIR must hold one complete set, that of the run before the kill
// or that of the killed run (it may have committed just before the signal):
// its record (.flightid-set) verified file by file with SHA-256, no file
// beside those it lists; or DIR is absent because no run has committed yet.
// After a SIGINT the killed process must have left nothing of its own (no
// staging folder, temporary or lock file); what SIGKILLs leave is swept by the
// next writer, and the last run leaves nothing but DIR.
//
// The kills are spread uniformly from a run's start over a window that begins
// at 1.5 times the time a whole run takes here and now (the fastest of three,
// measured first) and follows the load (about a fifth of the runs finish
// before their signal), so that they land before, during and after the files
// are written.
// FLIGHTID_FIT_KILLS (default 200) sets the number of kills, shared among
// four folders killed at once; what the kills found is printed. The default
// suite runs 40 (about 3 s of CPU), the `long` label the 200 of the issue.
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
#include "test_util.h"

namespace flightid {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// Starts `flightid fit exp.yaml --out=out/fit [--report] --quiet` in `work`.
pid_t StartFit(const std::string& work, bool report) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    if (::chdir(work.c_str()) != 0) ::_exit(126);
    const int null = ::open("/dev/null", O_WRONLY);
    ::dup2(null, 1);
    ::dup2(null, 2);
    const char* args[] = {FLIGHTID_CLI, "fit",   "exp.yaml", "--out=out/fit",
                          "--quiet",    nullptr, nullptr};
    if (report) args[5] = "--report";
    ::execv(FLIGHTID_CLI, const_cast<char* const*>(args));
    ::_exit(127);
  }
  return pid;
}

std::set<std::string> Entries(const std::string& dir) {
  std::set<std::string> names;
  for (const auto& e : fs::directory_iterator(dir))
    names.insert(e.path().filename().string());
  return names;
}

const std::set<std::string>& FilesOf(bool report) {
  static const std::set<std::string> plain = {"estimates.csv", "fit.json",
                                              "timehistories.csv"};
  static const std::set<std::string> with_report = {"estimates.csv", "fit.json",
                                                    "report.html", "report.md",
                                                    "timehistories.csv"};
  return report ? with_report : plain;
}

// The record text of the complete set in `dir`, or "" with why.
std::string CompleteSet(const std::string& dir, std::string* why) {
  try {
    OutputFolderReader reader(dir, {"fit.json"}, /*verify_checksums=*/true);
    std::set<std::string> listed;
    for (const auto& f : reader.record().files) listed.insert(f.name);
    if (listed != FilesOf(false) && listed != FilesOf(true)) {
      *why = "its record lists the files of no fit";
      return "";
    }
    listed.insert(kOutputSetRecordName);
    if (Entries(dir) != listed) {
      *why = "it holds files its record does not list";
      return "";
    }
    return testing::ReadFile(dir + "/" + kOutputSetRecordName);
  } catch (const InputError& e) {
    *why = e.what();
    return "";
  }
}

struct Study {
  std::string failure;
  double run_s = 0, last_window_s = 0;
  int kills = 0, by_sigint = 0, finished = 0, old_sets = 0, new_sets = 0,
      absent = 0, left_by_sigkill = 0;
};

Study Kills(const std::string& work, int kills, unsigned seed) {
  Study study;
  study.kills = kills;
  const std::string parent = work + "/out", dir = parent + "/fit";
  auto fail = [&](const std::string& what) {
    study.failure = work + ": " + what;
    return study;
  };
  // How long one whole run with the report takes here and now: the fastest
  // of three (the first also loads the program from disk).
  int status = 0;
  study.run_s = 1e9;
  for (int k = 0; k < 3; ++k) {
    const auto t0 = Clock::now();
    ::waitpid(StartFit(work, true), &status, 0);
    study.run_s = std::min(
        study.run_s, std::chrono::duration<double>(Clock::now() - t0).count());
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
      return fail("the calibration fit failed (status " +
                  std::to_string(status) + ")");
  }
  fs::remove_all(parent);

  std::mt19937 random(seed);
  // The window follows the load: it shrinks by 10 % after a run that
  // finished before its signal and grows by 3 % after one that did not, so
  // that about a fifth finish (0.22 ln 0.9 + 0.78 ln 1.03 = 0) and the other
  // kills spread over the whole run, its commit included.
  double window = 1.5 * study.run_s;
  std::uniform_real_distribution<double> fraction(0.0, 1.0);
  std::string previous;  // the record of the set DIR held before the kill
  std::set<std::string> left_before;  // beside DIR before the kill
  for (int i = 0; i < kills; ++i) {
    const bool report = random() % 2;
    const int signal = (random() % 2) ? SIGINT : SIGKILL;
    const double wait = fraction(random) * window;
    const pid_t pid = StartFit(work, report);
    std::this_thread::sleep_for(std::chrono::duration<double>(wait));
    ::kill(pid, signal);
    ::waitpid(pid, &status, 0);
    const std::string kill = "kill " + std::to_string(i) + " (" +
                             (signal == SIGINT ? "SIGINT" : "SIGKILL") +
                             " after " + std::to_string(wait * 1e3) + " ms" +
                             (report ? ", --report" : "") + ")";
    const bool killed = WIFSIGNALED(status) && WTERMSIG(status) == signal;
    const bool finished = WIFEXITED(status) && WEXITSTATUS(status) == 0;
    if (!killed && !finished) {
      return fail(kill + ": the fit ended otherwise (status " +
                  std::to_string(status) + ")");
    }
    study.finished += finished;
    window *= finished ? 0.9 : 1.03;
    study.last_window_s = window;
    study.by_sigint += killed && signal == SIGINT;
    std::string why, now;
    // Where a file system refuses RENAME_EXCHANGE, a SIGKILL between the two
    // renames of a commit leaves the old set aside (the next run puts it
    // back): it stands for DIR.
    std::string holder = dir;
    if (!fs::exists(dir) && fs::exists(parent)) {
      for (const std::string& e : Entries(parent)) {
        if (e.rfind(".fit.flightid-old-", 0) == 0) holder = parent + "/" + e;
      }
    }
    if (fs::exists(holder)) {
      now = CompleteSet(holder, &why);
      if (now.empty()) return fail(kill + ": DIR is not one set: " + why);
    }
    const std::string by_it = "by process " + std::to_string(pid) + "\n";
    const bool is_new = !now.empty() && now.find(by_it) != std::string::npos;
    if (is_new) {
      // The killed run's set: its own files.
      OutputFolderReader reader(holder);
      std::set<std::string> listed;
      for (const auto& f : reader.record().files) listed.insert(f.name);
      if (listed != FilesOf(report))
        return fail(kill + ": the new set lacks files of its run");
      ++study.new_sets;
    } else if (now == previous) {
      now.empty() ? ++study.absent : ++study.old_sets;
    } else {
      return fail(kill +
                  ": DIR holds neither the set before the kill nor "
                  "the killed run's");
    }
    if (finished && !is_new)
      return fail(kill + ": the run finished but its set is not in DIR");
    // What is left beside DIR.
    std::set<std::string> left =
        fs::exists(parent) ? Entries(parent) : std::set<std::string>{};
    left.erase("fit");
    if (signal == SIGINT || finished) {
      const std::string mine = "-" + std::to_string(pid) + "-";
      for (const std::string& e : left) {
        // Its own temporaries, or a lock file that was not there before.
        if (e.find(mine) != std::string::npos || !left_before.count(e))
          return fail(kill + " left " + e);
      }
    } else if (!left.empty()) {
      ++study.left_by_sigkill;
    }
    previous = now;
    left_before = left;
  }
  // A last whole run sweeps what the SIGKILLs left.
  ::waitpid(StartFit(work, false), &status, 0);
  std::string why;
  if (CompleteSet(dir, &why).empty()) return fail("at the end: " + why);
  if (Entries(parent) != std::set<std::string>{"fit"})
    return fail("the last run left " + *Entries(parent).rbegin());
  return study;
}

TEST(FitKill, EveryKillLeavesTheOldOrTheNewCompleteSet) {
  const char* env = std::getenv("FLIGHTID_FIT_KILLS");
  const int kills = env ? std::atoi(env) : 200;
  ASSERT_GT(kills, 0);
  constexpr int kStudies = 4;
  const std::string base =
      ::testing::TempDir() + "fit_kill_" + std::to_string(::getpid());
  std::vector<std::string> works;
  for (int k = 0; k < kStudies; ++k) {
    const std::string work = base + "/" + std::to_string(k);
    fs::create_directories(work);
    for (const char* f : {"good.csv", "good_model.yaml"}) {
      fs::copy_file(
          testing::SourcePath(std::string("tests/data/bad/support/") + f),
          work + "/" + f);
    }
    const std::string exp =
        "model: good_model.yaml\ntime: time\ndata: [good.csv]\n"
        "channels: {alpha: alpha, q: q, de: de}\nfit: {outputs: [alpha, q]}\n";
    FILE* out = std::fopen((work + "/exp.yaml").c_str(), "w");
    ASSERT_NE(out, nullptr);
    std::fputs(exp.c_str(), out);
    std::fclose(out);
    works.push_back(work);
  }
  const auto start = Clock::now();
  std::vector<Study> studies(kStudies);
  std::vector<std::thread> threads;
  for (int k = 0; k < kStudies; ++k) {
    const int share = kills / kStudies + (k < kills % kStudies ? 1 : 0);
    threads.emplace_back([&, k, share] {
      studies[static_cast<size_t>(k)] =
          Kills(works[static_cast<size_t>(k)], share, testing::Seed() + k);
    });
  }
  for (std::thread& t : threads) t.join();
  const double seconds =
      std::chrono::duration<double>(Clock::now() - start).count();
  Study all;
  for (const Study& s : studies) {
    EXPECT_EQ(s.failure, "");
    all.kills += s.kills;
    all.by_sigint += s.by_sigint;
    all.finished += s.finished;
    all.old_sets += s.old_sets;
    all.new_sets += s.new_sets;
    all.absent += s.absent;
    all.left_by_sigkill += s.left_by_sigkill;
    std::cout << "  one whole fit with --report: " << s.run_s * 1e3
              << " ms; kills within 1.5 times that at first, within "
              << s.last_window_s * 1e3 << " ms at the end\n";
  }
  std::cout << all.kills << " kills of flightid fit in " << seconds
            << " s: " << all.finished << " runs finished before the signal, "
            << all.by_sigint << " ended by SIGINT; DIR then held the set "
            << "before the kill " << all.old_sets << " times, the killed "
            << "run's " << all.new_sets << " times, nothing (no run had "
            << "committed) " << all.absent << " times; " << all.left_by_sigkill
            << " SIGKILLs left temporaries, swept by the next run\n";
  // Both outcomes are seen, or the kills did not reach the commit.
  EXPECT_GT(all.old_sets, 0);
  EXPECT_GT(all.new_sets, 0);
  EXPECT_GT(all.kills - all.finished, 0);
  fs::remove_all(base);
}

}  // namespace
}  // namespace flightid

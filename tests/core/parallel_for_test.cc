// The worker pool (flightid/core/parallel_for.h): every index runs exactly
// once, an exception reaches the caller, work nested inside a burst runs on
// its own thread, RunConcurrently really runs its halves at the same time,
// bursts from several program threads at once do not interfere, and a worker
// may run on every core the process may.
#include "flightid/core/parallel_for.h"

#include <gtest/gtest.h>
#include <sched.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <mutex>
#include <numeric>
#include <stdexcept>
#include <thread>
#include <vector>

namespace flightid {
namespace {

TEST(ParallelFor, RunsEveryIndexExactlyOnce) {
  for (int threads : {1, 2, 8}) {
    for (int n : {0, 1, 2, 3, 100}) {
      std::vector<std::atomic<int>> runs(static_cast<size_t>(n));
      for (int burst = 0; burst < 50; ++burst)
        ParallelFor(n, threads, [&](int i) { ++runs[static_cast<size_t>(i)]; });
      for (int i = 0; i < n; ++i)
        EXPECT_EQ(runs[static_cast<size_t>(i)].load(), 50)
            << "index " << i << " of " << n << " on " << threads;
    }
  }
}

TEST(ParallelFor, AnExceptionReachesTheCallerAndThePoolStaysUsable) {
  EXPECT_THROW(ParallelFor(16, 2,
                           [](int i) {
                             if (i == 7) throw std::runtime_error("seven");
                           }),
               std::runtime_error);
  std::atomic<int> sum{0};
  ParallelFor(10, 2, [&](int i) { sum += i; });
  EXPECT_EQ(sum.load(), 45);
}

TEST(ParallelFor, NestedWorkRunsOnItsOwnThread) {
  std::vector<int> inner(4 * 8, 0);
  ParallelFor(4, 2, [&](int i) {
    const std::thread::id outer = std::this_thread::get_id();
    ParallelFor(8, 2, [&](int j) {
      EXPECT_EQ(std::this_thread::get_id(), outer);
      inner[static_cast<size_t>(i * 8 + j)] += 1;
    });
    // Nothing is free inside a burst: the caller's one-thread path.
    EXPECT_FALSE(RunConcurrently([] {}, [] {}));
  });
  EXPECT_EQ(std::accumulate(inner.begin(), inner.end(), 0), 32);
}

TEST(RunConcurrently, TheTwoHalvesRunAtTheSameTime) {
  if (PoolWorkers() == 0) GTEST_SKIP() << "one hardware thread: no worker";
  // Each half waits for the other to have started: run one after the other,
  // they would never return.
  for (int round = 0; round < 100; ++round) {
    std::atomic<bool> here_started{false}, there_started{false};
    std::thread::id here_id, there_id;
    ASSERT_TRUE(RunConcurrently(
        [&] {
          here_id = std::this_thread::get_id();
          here_started = true;
          SpinUntil([&] { return there_started.load(); });
        },
        [&] {
          there_id = std::this_thread::get_id();
          there_started = true;
          SpinUntil([&] { return here_started.load(); });
        }));
    EXPECT_NE(here_id, there_id);
  }
}

TEST(ParallelFor, BurstsFromSeveralThreadsAtOnce) {
  // Program threads (as batch's) compete for the pool: the losers run their
  // bursts alone; every sum is still complete.
  std::vector<std::thread> callers;
  std::vector<long> sums(4, 0);
  for (int c = 0; c < 4; ++c) {
    callers.emplace_back([&sums, c] {
      for (int burst = 0; burst < 200; ++burst) {
        std::vector<long> parts(32, 0);
        ParallelFor(32, 2,
                    [&](int i) { parts[static_cast<size_t>(i)] = i + 1; });
        sums[static_cast<size_t>(c)] +=
            std::accumulate(parts.begin(), parts.end(), 0L);
      }
    });
  }
  for (auto& t : callers) t.join();
  for (long s : sums) EXPECT_EQ(s, 200L * 528);
}

// A worker is created to run on another core than its creator's (so that it
// starts at once), then allows itself every core the process may use: left
// as created, a worker would never run on its creator's core.
TEST(ParallelFor, AWorkerMayRunOnEveryCoreOfTheProcess) {
  if (PoolWorkers() == 0) GTEST_SKIP() << "one hardware thread: no worker";
  cpu_set_t process;
  ASSERT_EQ(sched_getaffinity(0, sizeof process, &process), 0);
  const std::thread::id caller = std::this_thread::get_id();
  std::atomic<bool> seen{false};
  cpu_set_t worker;
  CPU_ZERO(&worker);
  // The caller may take every index of a burst before a worker joins: bursts
  // of indices that each last long enough for one to join, until one has.
  for (int burst = 0; burst < 1000 && !seen; ++burst) {
    ParallelFor(2, 2, [&](int) {
      if (std::this_thread::get_id() == caller) {
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
      } else if (!seen.exchange(true)) {
        sched_getaffinity(0, sizeof worker, &worker);
      }
    });
  }
  ASSERT_TRUE(seen) << "no worker joined in 1000 bursts";
  EXPECT_TRUE(CPU_EQUAL(&worker, &process))
      << "the worker may run on " << CPU_COUNT(&worker) << " of the "
      << CPU_COUNT(&process) << " cores of the process";
}

// RunOnThreads: the job runs once on each of its threads, this one among
// them, and an exception of this thread's job comes out only after the other
// threads' jobs have returned (they use the caller's data).
TEST(RunOnThreads, EachThreadRunsTheJobOnceAndAnExceptionWaitsForTheOthers) {
  const std::thread::id caller = std::this_thread::get_id();
  std::mutex lock;
  std::vector<std::thread::id> ran;
  RunOnThreads(3, [&] {
    const std::lock_guard<std::mutex> guard(lock);
    ran.push_back(std::this_thread::get_id());
  });
  ASSERT_EQ(ran.size(), 3u);
  EXPECT_EQ(std::count(ran.begin(), ran.end(), caller), 1);
  EXPECT_NE(ran[0], ran[1]);
  EXPECT_NE(ran[0], ran[2]);
  EXPECT_NE(ran[1], ran[2]);
  std::atomic<int> finished{0};
  EXPECT_THROW(
      RunOnThreads(3,
                   [&] {
                     if (std::this_thread::get_id() == caller)
                       throw std::runtime_error("here");
                     std::this_thread::sleep_for(std::chrono::milliseconds(20));
                     ++finished;
                   }),
      std::runtime_error);
  EXPECT_EQ(finished.load(), 2);
}

// A child of fork() has no workers (only the forking thread is copied): its
// bursts run on its one thread instead of waiting for a worker that is not
// there. The child kills itself after 10 s if it waits anyway.
TEST(ParallelFor, AForkedChildRunsItsWorkAlone) {
  if (PoolWorkers() == 0) GTEST_SKIP() << "one hardware thread";
  ParallelFor(8, 2, [](int) {});  // the pool has started
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    alarm(10);
    std::atomic<int> sum{0};
    ParallelFor(10, 2, [&](int i) { sum += i; });
    const bool concurrent = RunConcurrently([] {}, [] {});
    _exit(sum == 45 && !concurrent && PoolWorkers() == 0 ? 0 : 1);
  }
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status)) << "the child was killed (it waited)";
  EXPECT_EQ(WEXITSTATUS(status), 0);
}

}  // namespace
}  // namespace flightid

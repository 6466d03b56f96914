#include "flightid/core/parallel_for.h"

#include <pthread.h>
#include <sched.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <exception>
#include <memory>
#include <mutex>
#include <system_error>
#include <thread>
#include <vector>

#include "flightid/core/memory.h"

namespace flightid {

namespace {

using Clock = std::chrono::steady_clock;

// How long an idle worker looks for the next burst before it sleeps: longer
// than the serial stretches between the bursts of one fit (a trust-region
// step, a cost-only simulation), short enough that a finished fit does not
// keep a core busy.
constexpr auto kSpin = std::chrono::microseconds(500);
// Joins after the publisher closed a burst read at least this.
constexpr int kClosed = 1 << 20;

// One burst: indices [0, n) taken one at a time by the publisher and up to
// `wanted` workers.
struct Burst {
  const std::function<void(int)>* f = nullptr;
  int n = 0;
  int wanted = 0;
  std::atomic<int> next{0};
  std::atomic<int> joined{0};
  std::atomic<int> finished{0};
  std::mutex error_mutex;
  std::exception_ptr error;

  // Runs indices until none is left; the first exception stops the burst.
  void Run() {
    for (int i = next++; i < n; i = next++) {
      try {
        (*f)(i);
      } catch (...) {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (!error) error = std::current_exception();
        next = n;
      }
    }
  }
};

// True on a pool worker, and on a publishing thread during its burst: work
// started there runs on that thread (std::mutex::try_lock by its owner is
// undefined, and the pool has one burst at a time).
thread_local bool in_parallel = false;

struct Inside {
  Inside() { in_parallel = true; }
  ~Inside() { in_parallel = false; }
};

class Pool {
 public:
  static Pool& Get() {
    // Never destroyed: the workers outlive static destruction.
    static Pool* pool = new Pool();
    return *pool;
  }

  int size() const { return forked_ ? 0 : size_; }

  // The burst lock: one burst at a time; false when another holds it.
  std::unique_lock<std::mutex> TryAcquire() {
    std::unique_lock<std::mutex> lock(busy_, std::try_to_lock);
    return lock;
  }

  // Starts the workers, once.
  void Start() {
    if (forked_) return;
    std::call_once(started_, [this] {
      for (int i = 0; i < size_; ++i)
        StartElsewhere([this] { Work(); }, /*detached=*/true);
      running_ = size_ > 0;
    });
  }

  bool running() const { return running_ && !forked_; }

  // Hands `burst` to the workers (the caller holds the burst lock).
  void Publish(const std::shared_ptr<Burst>& burst) {
    Start();
    bool wake = false;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      burst_ = burst;
      generation_.fetch_add(1, std::memory_order_release);
      wake = sleeping_ > 0;
    }
    if (wake) wakeup_.notify_all();
  }

 private:
  Pool()
      : size_(std::max(
            0, static_cast<int>(std::thread::hardware_concurrency()) - 1)) {
    // A child of fork() has the forking thread only: its pool has no
    // workers (the Python module's users fork with multiprocessing).
    ::pthread_atfork(nullptr, nullptr, [] { forked_ = true; });
  }

  void Work() {
    // The memory a worker's share of a fit uses, mapped at once
    // (core/memory.h): its stack, and its malloc arena for the buffers of a
    // log read ahead (identify/internal/experiment_record.h), its normal
    // sums and its sensitivity columns. On the VM of bench/RESULTS.md, 512
    // KiB made the reading of a command-line ATTAS fit 0.3 ms shorter than
    // 256 KiB, and 1 MiB no shorter (61 runs each, in turns).
    PrefaultMemory(size_t{512} << 10, size_t{64} << 10);
    in_parallel = true;
    std::uint64_t seen = 0;
    for (;;) {
      const std::shared_ptr<Burst> burst = Next(&seen);
      if (!burst) continue;
      if (burst->joined.fetch_add(1, std::memory_order_acq_rel) <
          burst->wanted) {
        burst->Run();
        burst->finished.fetch_add(1, std::memory_order_release);
      }
    }
  }

  // Waits for a burst newer than *seen: spinning for kSpin, then asleep.
  std::shared_ptr<Burst> Next(std::uint64_t* seen) {
    const Clock::time_point until = Clock::now() + kSpin;
    for (int spins = 0; generation_.load(std::memory_order_acquire) == *seen;
         ++spins) {
      CpuRelax();
      if ((spins & 255) == 255 && Clock::now() > until) {
        std::unique_lock<std::mutex> lock(mutex_);
        ++sleeping_;
        wakeup_.wait(lock, [&] {
          return generation_.load(std::memory_order_relaxed) != *seen;
        });
        --sleeping_;
        break;
      }
    }
    std::lock_guard<std::mutex> lock(mutex_);
    *seen = generation_.load(std::memory_order_relaxed);
    return burst_;
  }

  static inline std::atomic<bool> forked_{false};
  std::atomic<bool> running_{false};
  const int size_;
  std::once_flag started_;
  std::mutex busy_;
  std::mutex mutex_;  // burst_, sleeping_ and the wakeup
  std::condition_variable wakeup_;
  std::atomic<std::uint64_t> generation_{0};
  std::shared_ptr<Burst> burst_;
  int sleeping_ = 0;
};

// Closes `burst` to new workers and waits for the ones that joined.
void Finish(Burst* burst) {
  const int joined = burst->joined.exchange(kClosed, std::memory_order_acq_rel);
  const int participants = std::min(joined, burst->wanted);
  SpinUntil([&] {
    return burst->finished.load(std::memory_order_acquire) >= participants;
  });
}

}  // namespace

pthread_t StartElsewhere(std::function<void()> body, bool detached) {
  struct Start {
    std::function<void()> body;
    cpu_set_t allowed;
    bool restore = false;
  };
  auto start = std::make_unique<Start>();
  start->body = std::move(body);
  pthread_attr_t attr;
  ::pthread_attr_init(&attr);
  if (detached) ::pthread_attr_setdetachstate(&attr, PTHREAD_CREATE_DETACHED);
  const int here = ::sched_getcpu();
  CPU_ZERO(&start->allowed);
  if (here >= 0 &&
      ::sched_getaffinity(0, sizeof start->allowed, &start->allowed) == 0) {
    cpu_set_t elsewhere = start->allowed;
    CPU_CLR(here, &elsewhere);
    start->restore =
        CPU_COUNT(&elsewhere) > 0 &&
        ::pthread_attr_setaffinity_np(&attr, sizeof elsewhere, &elsewhere) == 0;
  }
  pthread_t thread;
  const int error = ::pthread_create(
      &thread, &attr,
      [](void* arg) -> void* {
        const std::unique_ptr<Start> start(static_cast<Start*>(arg));
        if (start->restore) {
          ::sched_setaffinity(0, sizeof start->allowed, &start->allowed);
        }
        start->body();
        return nullptr;
      },
      start.get());
  ::pthread_attr_destroy(&attr);
  if (error != 0) {
    throw std::system_error(error, std::generic_category(),
                            "cannot start a thread");
  }
  start.release();  // the thread's now
  return thread;
}

int PoolWorkers() { return Pool::Get().size(); }

void StartParallelWorkers() { Pool::Get().Start(); }

bool ParallelWorkersStarted() { return Pool::Get().running(); }

void RunOnThreads(int threads, const std::function<void()>& job) {
  std::vector<pthread_t> others;
  std::exception_ptr error;
  try {
    for (int t = 1; t < threads; ++t)
      others.push_back(StartElsewhere(job, /*detached=*/false));
    job();
  } catch (...) {
    error = std::current_exception();
  }
  for (pthread_t t : others) ::pthread_join(t, nullptr);
  if (error) std::rethrow_exception(error);
}

void ParallelFor(int n, int threads, const std::function<void(int)>& f) {
  auto serial = [&] {
    for (int i = 0; i < n; ++i) f(i);
  };
  if (threads <= 1 || n <= 1 || in_parallel) return serial();
  Pool& pool = Pool::Get();
  if (pool.size() == 0) return serial();
  const std::unique_lock<std::mutex> busy = pool.TryAcquire();
  if (!busy.owns_lock()) return serial();
  auto burst = std::make_shared<Burst>();
  burst->f = &f;
  burst->n = n;
  burst->wanted = std::min({threads, n, pool.size() + 1}) - 1;
  const Inside inside;
  pool.Publish(burst);
  burst->Run();
  Finish(burst.get());
  if (burst->error) std::rethrow_exception(burst->error);
}

bool RunConcurrently(const std::function<void()>& here,
                     const std::function<void()>& there) {
  if (in_parallel) return false;
  Pool& pool = Pool::Get();
  if (pool.size() == 0) return false;
  const std::unique_lock<std::mutex> busy = pool.TryAcquire();
  if (!busy.owns_lock()) return false;
  const std::function<void(int)> task = [&](int) { there(); };
  auto burst = std::make_shared<Burst>();
  burst->f = &task;
  burst->n = 1;
  burst->wanted = 1;
  const Inside inside;
  pool.Publish(burst);
  std::exception_ptr error;
  try {
    here();
  } catch (...) {
    error = std::current_exception();
  }
  // `there` is the worker's: wait for one to have taken it and finished.
  SpinUntil(
      [&] { return burst->finished.load(std::memory_order_acquire) >= 1; });
  if (error) std::rethrow_exception(error);
  if (burst->error) std::rethrow_exception(burst->error);
  return true;
}

}  // namespace flightid

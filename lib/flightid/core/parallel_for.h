// Work on several cores: f(0) .. f(n - 1) on this thread and the workers of
// one process-wide pool.
//
// An estimator's parallel work comes in short bursts: the segments of one
// Jacobian evaluation, the two halves of one segment's sensitivities, the
// outputs of the colored-residual correction, each a fraction of a
// millisecond to a few milliseconds, tens of them per fit. Starting a thread
// for each costs about 60 us on a virtual machine and waking a sleeping one
// about 25 us (bench/RESULTS.md), as much as the work of a small fit's burst.
// The pool's workers are started once, at the first parallel call (or
// earlier: StartParallelWorkers), and after each burst wait for the next one
// spinning for a while (as OpenMP runtimes do, GOMP_SPINCOUNT) before they
// sleep.
//
// One burst at a time: a call made while the pool is busy (from a worker, or
// from another thread of the program) runs its work on the calling thread,
// so nesting cannot deadlock and batch's whole-fit threads are not disturbed.
// Every index is run exactly once; which thread runs it is not defined, so
// f must write only to what belongs to its index.
#pragma once

#include <pthread.h>

#include <functional>
#include <thread>
#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#endif

namespace flightid {

// f(0) .. f(n - 1) on up to `threads` threads (this one included); returns
// when all are done. With threads <= 1, n <= 1 or the pool busy, in order on
// this thread.
void ParallelFor(int n, int threads, const std::function<void(int)>& f);

// Runs `here` on this thread and `there` on a pool worker at the same time,
// as two halves of one computation that wait for each other (a producer and
// its consumer); returns when both are done. Returns false, having run
// neither, when no worker is free (the pool busy or the machine with one
// core): the caller then takes its one-thread path.
bool RunConcurrently(const std::function<void()>& here,
                     const std::function<void()>& there);

// The workers the pool has or would start: hardware threads - 1.
int PoolWorkers();

// Starts the pool's workers now, if they are not running, without waiting
// for them. A new thread takes about 1 ms to run its first instruction on
// the 2-core virtual machine of bench/RESULTS.md, even started on the other
// core (StartElsewhere): started at the first parallel call, the worker
// missed the first 16 of the 36 bursts of a command-line ATTAS fit, which
// the calling thread then ran alone. A command that will fit calls this
// before it reads its inputs, so that the start overlaps the reading (and
// the worker reads one of two logs: ReadLogsAhead).
void StartParallelWorkers();

// Whether the pool's workers have been started (by StartParallelWorkers or a
// parallel call), so that work handed to them now costs no thread start.
bool ParallelWorkersStarted();

// Runs `body` on a new thread, created to start on another core than the
// calling thread's where the process may use one, which then allows itself
// every core the process may use. The scheduler puts a new thread on its
// creator's core, where it waits until the creator blocks or is preempted:
// on the 2-core VM of bench/RESULTS.md, the pool's worker of a command-line
// fit, whose creator goes on reading the inputs, ran its first instruction
// 0.6 to 4.2 ms after it was created (12 runs); created to start elsewhere,
// 0.7 to 1.4 ms after (11 of 12 runs), and 0.1 to 0.4 ms in a loop of
// starts. `body` must not throw.
// Join the thread with pthread_join unless `detached`. Throws
// std::system_error if no thread can be started.
pthread_t StartElsewhere(std::function<void()> body, bool detached);

// Runs `job` on `threads` threads at once, whole runs rather than bursts
// (batch's fits, Monte Carlo's refits): this thread and threads - 1 started
// with StartElsewhere, each calling `job` once (it takes its own share of the
// work); returns when all have returned. An exception from this thread's
// `job`, or from starting a thread, is rethrown once the others have ended;
// `job` must not throw on the others.
void RunOnThreads(int threads, const std::function<void()>& job);

// Waits for `done()` (another thread's progress, expected within
// microseconds): spinning, then yielding the core, in case the other thread
// was descheduled.
// One turn of a spin-wait: the processor's pause hint where it has one.
inline void CpuRelax() {
#if defined(__x86_64__) || defined(__i386__)
  _mm_pause();
#else
  std::this_thread::yield();
#endif
}

template <typename Done>
void SpinUntil(Done&& done) {
  for (int spins = 0; !done(); ++spins) {
    if (spins < 4096) {
      CpuRelax();
    } else {
      std::this_thread::yield();
    }
  }
}

}  // namespace flightid

// Peak heap use of a piece of code, for the memory figures of bench/RESULTS.md
// (issue #7).
//
// bench/heap_tracker.cc replaces malloc and its family in the benchmark
// programs with thin wrappers around glibc's (__libc_malloc, ...) that, while
// tracking is on, add and subtract each block's usable size
// (malloc_usable_size) to a running total and keep its maximum. Everything the
// code allocates counts: Eigen (malloc), Ceres and the standard library
// (operator new).
//   HeapTracker t;               // tracking on, peak = current
//   RunTheFit();
//   int64_t bytes = t.PeakBytes();  // the most the code held beyond what was
//   live before
#ifndef FLIGHTID_BENCH_HEAP_TRACKER_H_
#define FLIGHTID_BENCH_HEAP_TRACKER_H_

#include <cstdint>

namespace flightid::bench {

class HeapTracker {
 public:
  HeapTracker();
  ~HeapTracker();
  HeapTracker(const HeapTracker&) = delete;
  HeapTracker& operator=(const HeapTracker&) = delete;
  // The peak, so far, of the bytes allocated since construction and not yet
  // freed (blocks freed that were allocated before construction count
  // negative).
  int64_t PeakBytes() const;
};

}  // namespace flightid::bench

#endif  // FLIGHTID_BENCH_HEAP_TRACKER_H_

// Counting wrappers around glibc's allocator (see heap_tracker.h). glibc lets a
// program define malloc, free, calloc, realloc, memalign, posix_memalign,
// aligned_alloc, valloc and pvalloc itself ("Replacing malloc", glibc
// manual 3.2.5); the originals stay reachable as __libc_*. Only one tracker is
// active at a time (the benchmarks are single-threaded around it; the counters
// are atomic because the code measured may use threads).
#include "heap_tracker.h"

#include <malloc.h>

#include <atomic>
#include <cerrno>
#include <cstddef>

extern "C" {
void* __libc_malloc(size_t);
void* __libc_calloc(size_t, size_t);
void* __libc_realloc(void*, size_t);
void* __libc_memalign(size_t, size_t);
void __libc_free(void*);
}

namespace {

std::atomic<bool> tracking{false};
std::atomic<int64_t> live{0};
std::atomic<int64_t> peak{0};

void Allocated(void* p) {
  if (p == nullptr || !tracking.load(std::memory_order_relaxed)) return;
  const int64_t now =
      live.fetch_add(static_cast<int64_t>(malloc_usable_size(p))) +
      static_cast<int64_t>(malloc_usable_size(p));
  int64_t seen = peak.load(std::memory_order_relaxed);
  while (now > seen && !peak.compare_exchange_weak(seen, now)) {
  }
}

void Freed(void* p) {
  if (p == nullptr || !tracking.load(std::memory_order_relaxed)) return;
  live.fetch_sub(static_cast<int64_t>(malloc_usable_size(p)));
}

}  // namespace

extern "C" {

void* malloc(size_t n) {
  void* p = __libc_malloc(n);
  Allocated(p);
  return p;
}

void free(void* p) {
  Freed(p);
  __libc_free(p);
}

void* calloc(size_t count, size_t n) {
  void* p = __libc_calloc(count, n);
  Allocated(p);
  return p;
}

void* realloc(void* old, size_t n) {
  Freed(old);
  void* p = __libc_realloc(old, n);
  // A failed realloc keeps the old block.
  Allocated(p != nullptr || n == 0 ? p : old);
  return p;
}

void* memalign(size_t alignment, size_t n) {
  void* p = __libc_memalign(alignment, n);
  Allocated(p);
  return p;
}

void* aligned_alloc(size_t alignment, size_t n) {
  return memalign(alignment, n);
}

int posix_memalign(void** out, size_t alignment, size_t n) {
  if (alignment % sizeof(void*) != 0 || (alignment & (alignment - 1)) != 0)
    return EINVAL;
  void* p = memalign(alignment, n);
  if (p == nullptr && n != 0) return ENOMEM;
  *out = p;
  return 0;
}

void* valloc(size_t n) { return memalign(4096, n); }

void* pvalloc(size_t n) { return memalign(4096, (n + 4095) / 4096 * 4096); }

}  // extern "C"

namespace flightid::bench {

HeapTracker::HeapTracker() {
  tracking.store(false);
  live.store(0);
  peak.store(0);
  tracking.store(true);
}

HeapTracker::~HeapTracker() { tracking.store(false); }

int64_t HeapTracker::PeakBytes() const { return peak.load(); }

}  // namespace flightid::bench

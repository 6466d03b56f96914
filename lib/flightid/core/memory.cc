#include "flightid/core/memory.h"

#include <cstdint>
#include <cstdlib>  // defines __GLIBC__ with the GNU C library

#if defined(__GLIBC__)
#include <malloc.h>
#endif
#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace flightid {

namespace {

#if defined(__linux__)
#ifndef MADV_POPULATE_WRITE
#define MADV_POPULATE_WRITE 23  // Linux 5.14, <linux/mman.h>
#endif

constexpr uintptr_t kPage = 4096;

// Maps the whole pages of [begin, end) for writing; false if the kernel
// refused (the range is not all mapped, or the kernel has no
// MADV_POPULATE_WRITE).
bool Populate(uintptr_t begin, uintptr_t end) {
  begin = (begin + kPage - 1) & ~(kPage - 1);
  end &= ~(kPage - 1);
  if (end <= begin) return true;
  return ::madvise(reinterpret_cast<void*>(begin), end - begin,
                   MADV_POPULATE_WRITE) == 0;
}
#endif

}  // namespace

void RetainFreedMemory() {
#if defined(__GLIBC__)
  mallopt(M_MMAP_THRESHOLD, 32 << 20);  // the largest value glibc accepts
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
#endif
}

bool PrefaultMemory(size_t heap_bytes, size_t stack_bytes) {
#if defined(__linux__)
  bool mapped = true;
  if (heap_bytes > 0) {
    // A block from the top of the arena, given back at once: with the
    // thresholds of RetainFreedMemory it joins the top again, mapped, and the
    // next allocations are carved from it.
    void* block = std::malloc(heap_bytes);
    if (block) {
      const auto begin = reinterpret_cast<uintptr_t>(block);
      mapped = Populate(begin, begin + heap_bytes);
      std::free(block);
    }
  }
  if (stack_bytes > 0) {
    // The stack below this frame. The main thread's stack grows on demand
    // and madvise maps only what is already reserved: a range reaching below
    // the reservation is refused whole, so it is halved until it fits.
    volatile char here = 0;
    const auto top = reinterpret_cast<uintptr_t>(&here);
    bool stack = false;
    for (size_t bytes = stack_bytes; !stack && bytes >= 2 * kPage; bytes /= 2) {
      stack = bytes < top && Populate(top - bytes, top - kPage);
    }
    mapped = mapped && stack;
  }
  return mapped;
#else
  (void)heap_bytes;
  (void)stack_bytes;
  return false;
#endif
}

}  // namespace flightid

// PrefaultMemory (flightid/core/memory.h): the heap and the stack it maps
// are then touched without page faults. Page faults are counted by the
// kernel per thread (getrusage RUSAGE_THREAD, ru_minflt); each test runs on a
// thread of its own, whose stack and malloc arena nothing has touched yet,
// so without PrefaultMemory each 4 KiB page touched would be one fault.
#include "flightid/core/memory.h"

#include <gtest/gtest.h>
#include <sys/resource.h>

#include <cstdlib>
#include <cstring>
#include <thread>

namespace flightid {
namespace {

long MinorFaults() {
  rusage usage;
  getrusage(RUSAGE_THREAD, &usage);
  return usage.ru_minflt;
}

constexpr size_t kPage = 4096;

TEST(PrefaultMemory, TheHeapItMapsIsTouchedWithoutPageFaults) {
  RetainFreedMemory();
  constexpr size_t kHeap = size_t{2} << 20;  // 512 pages
  std::thread([&] {
    if (!PrefaultMemory(kHeap, 0)) {
      GTEST_SKIP() << "the kernel has no MADV_POPULATE_WRITE (Linux 5.14)";
    }
    // Blocks carved from what PrefaultMemory mapped: 3/4 of it.
    constexpr size_t kBlock = 64 << 10;
    void* blocks[24];
    const long before = MinorFaults();
    for (void*& b : blocks) {
      b = std::malloc(kBlock);
      std::memset(b, 1, kBlock);
    }
    const long faults = MinorFaults() - before;
    for (void* b : blocks) std::free(b);
    // 384 pages touched; unmapped, each would fault once. A few faults are
    // allowed for pages the allocator keeps its own records in.
    EXPECT_LT(faults, 16) << "faults for 384 pages of heap";
  }).join();
}

// Touches `bytes` of stack below the caller's frame.
__attribute__((noinline)) void TouchStack(size_t bytes) {
  volatile char stack[192 << 10];
  for (size_t i = 0; i < bytes && i < sizeof stack; i += kPage) stack[i] = 1;
  stack[sizeof stack - 1] = 1;
}

TEST(PrefaultMemory, TheStackItMapsIsTouchedWithoutPageFaults) {
  std::thread([] {
    if (!PrefaultMemory(0, 256 << 10)) {
      GTEST_SKIP() << "the kernel has no MADV_POPULATE_WRITE (Linux 5.14)";
    }
    const long before = MinorFaults();
    TouchStack(192 << 10);  // 48 pages
    EXPECT_LT(MinorFaults() - before, 4) << "faults for 48 pages of stack";
  }).join();
}

TEST(PrefaultMemory, TheMainThreadsStackIsMappedAsFarAsItIsReserved) {
  // The main thread's stack grows on demand: PrefaultMemory maps the part
  // already reserved and still says so.
  EXPECT_TRUE(PrefaultMemory(0, size_t{8} << 20));
}

}  // namespace
}  // namespace flightid

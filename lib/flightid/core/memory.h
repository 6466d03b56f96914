// Allocator settings and page mapping for programs that run fits.
//
// glibc returns large freed blocks to the kernel (blocks over the mmap
// threshold are unmapped, and the heap top is trimmed). A fit allocates
// Jacobian-sized buffers (samples x outputs x unknowns doubles) in every solver
// run and in the covariance evaluation; when those pages go back to the kernel
// each run faults them in again, which cost more than the fit's arithmetic
// (bench/RESULTS.md: 95 ms instead of 40 ms for the 6000-sample fit). Programs
// call RetainFreedMemory() once at start: blocks up to 32 MiB come from the
// heap, and up to 256 MiB of freed memory is kept for reuse. A no-op where the
// C library is not glibc.
//
// The first touch of each page of memory is a page fault. On the 2-core
// virtual machine of bench/RESULTS.md one fault of an anonymous page costs
// about 10 us, while madvise(MADV_POPULATE_WRITE) maps pages at about 1 us
// each; a command-line fit of the ATTAS experiment touched about 550 pages,
// 200 of them heap and 19 stack. PrefaultMemory maps the heap and stack such
// a command will use in one call each.
#pragma once

#include <cstddef>

namespace flightid {

void RetainFreedMemory();

// Maps the next `heap_bytes` of the calling thread's heap (its malloc arena)
// and up to `stack_bytes` of its stack below the caller's frame, as a program
// would when it first touched them. Call it after RetainFreedMemory (the
// heap then keeps what it grew; without it, glibc maps a block over 128 KiB
// apart and unmaps it when freed). Best effort: where the kernel cannot
// (Linux before 5.14, another system) it maps nothing and returns false, and
// the pages are mapped as they are touched.
bool PrefaultMemory(size_t heap_bytes, size_t stack_bytes);

}  // namespace flightid

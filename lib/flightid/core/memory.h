// Allocator settings for programs that run fits.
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
#pragma once

namespace flightid {

void RetainFreedMemory();

}  // namespace flightid

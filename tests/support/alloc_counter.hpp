// Run-time allocation counter for tests (SPEC §11, STYLE 7).
//
// Linking the `didslam_alloc_counter` object library into a test binary
// replaces the C allocator (malloc, calloc, realloc, reallocarray, memalign,
// aligned_alloc, posix_memalign, valloc, pvalloc, free) and every form of the
// global operator new/delete with versions that count each allocating call
// and forward to glibc's own allocator. A test reads the count before and
// after a region; the difference is the number of heap allocations made in it.
//
// Not available with ASan (it replaces the allocator itself): when the build
// uses DIDSLAM_SANITIZE the target does not exist, so guard with
// `if(TARGET didslam_alloc_counter)`.
#pragma once

namespace didslam::test {

/// Heap allocations (malloc, calloc, realloc, memalign, aligned_alloc, posix_memalign, valloc/pvalloc if present, every operator new form) made by the process since start.
unsigned long allocationCount();

}  // namespace didslam::test

#pragma once
// Keeps freed heap memory in the process for reuse (glibc's malloc; elsewhere a no-op).
// Process-wide malloc tuning, not numerics: the `opshock` command and the benchmarks' main()
// call it, the libraries do not.
//
// Every Newton iteration of a time step that refactorizes allocates and frees UMFPACK's numeric
// factorization (about 9 MB on the default 128 x 112 grid), and the steps allocate and free
// vectors and matrices of the whole system. glibc maps blocks above its mmap threshold afresh
// and returns them on free, and trims the heap's top when more than its trim threshold is free:
// each factorization then starts with fresh pages, a page fault and the kernel's zeroing per
// 4 KiB. With the thresholds raised the blocks are reused, which saves that system time on
// every refactorization and leaves the results unchanged (docs/performance.md has the figures).

namespace opshock {

// Raises glibc's mmap threshold to 32 MiB (its largest; larger blocks, such as the
// factorization of a very fine grid, are still mapped) and its trim threshold to 256 MiB.
// Returns false when the C library refused (or is not glibc), as under AddressSanitizer, whose
// allocator replaces glibc's. Call once, early in main().
bool keep_freed_heap_memory();

}  // namespace opshock

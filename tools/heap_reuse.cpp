#include "tools/heap_reuse.hpp"

#include <cstdlib>  // defines __GLIBC__ (through <features.h>) under glibc

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace opshock {

bool keep_freed_heap_memory() {
#if defined(__GLIBC__)
  constexpr int kMmapThreshold = 32 << 20;   // glibc's upper limit (HEAP_MAX_SIZE / 2)
  constexpr int kTrimThreshold = 256 << 20;
  const bool mmap_set = mallopt(M_MMAP_THRESHOLD, kMmapThreshold) == 1;
  const bool trim_set = mallopt(M_TRIM_THRESHOLD, kTrimThreshold) == 1;
  return mmap_set && trim_set;
#else
  return false;
#endif
}

}  // namespace opshock

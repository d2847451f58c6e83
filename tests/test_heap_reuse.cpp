// The heap's reuse of freed blocks (tools/heap_reuse.hpp): under glibc a 30 MiB block comes
// from the heap once the thresholds are set; under AddressSanitizer the thresholds are refused.

#include "tools/heap_reuse.hpp"

#include <gtest/gtest.h>

#include <cstddef>
#include <cstdlib>
#include <cstring>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

// AddressSanitizer replaces glibc's allocator (and refuses its thresholds).
#if defined(__SANITIZE_ADDRESS__)
#define OPSHOCK_TEST_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define OPSHOCK_TEST_ASAN 1
#endif
#endif

namespace opshock {
namespace {

// Blocks up to 32 MiB (the default grid's numeric factorization is 9 MB) come from the heap,
// where a freed one is reused by the next refactorization, instead of being mapped afresh (glibc
// maps every block above 128 KiB until its dynamic threshold has risen past that size).
TEST(HeapReuse, BlocksBelow32MiBComeFromTheHeap) {
#if defined(OPSHOCK_TEST_ASAN)
  EXPECT_FALSE(keep_freed_heap_memory()) << "AddressSanitizer's allocator took glibc's thresholds";
  GTEST_SKIP() << "the heap is AddressSanitizer's";
#elif defined(__GLIBC__)
  ASSERT_TRUE(keep_freed_heap_memory());
  constexpr std::size_t kBytes = 30u << 20;
  const std::size_t mapped_before = mallinfo2().hblkhd;
  void* volatile p = std::malloc(kBytes);
  ASSERT_NE(p, nullptr);
  std::memset(p, 1, kBytes);
  EXPECT_EQ(mallinfo2().hblkhd, mapped_before) << "the 30 MiB block was mapped";
  std::free(p);
#else
  GTEST_SKIP() << "the heap thresholds are glibc's";
#endif
}

}  // namespace
}  // namespace opshock

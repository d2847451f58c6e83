// The thread utilities of core/: parallel_chunks hands every index to exactly one call of its
// body whatever the thread count and chunk size, and solver.threads' resolution.

#include "core/parallel_chunks.hpp"
#include "core/thread_count.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

namespace opshock {
namespace {

TEST(ParallelChunks, EveryIndexOnceAtAnyThreadCountAndChunk) {
  for (int threads : {1, 2, 3, 8})
    for (int chunk : {1, 4, 7, 1000})
      for (int count : {0, 1, 6, 7, 8, 50, 1001}) {
        std::vector<int> visits(static_cast<std::size_t>(count), 0);
        std::vector<int> lengths(static_cast<std::size_t>(count), 0);
        parallel_chunks(threads, count, chunk, [&](int begin, int end) {
          ASSERT_LT(begin, end);
          for (int i = begin; i < end; ++i) {
            ++visits[static_cast<std::size_t>(i)];
            lengths[static_cast<std::size_t>(i)] = end - begin;
          }
        });
        for (int i = 0; i < count; ++i) {
          EXPECT_EQ(visits[static_cast<std::size_t>(i)], 1)
              << "index " << i << ", " << threads << " threads, chunk " << chunk << ", count "
              << count;
          // One thread: one call over everything; more: chunks of `chunk`, the last shorter.
          const int want = threads <= 1 || count <= chunk
                               ? count
                               : (i / chunk + 1) * chunk <= count ? chunk : count % chunk;
          EXPECT_EQ(lengths[static_cast<std::size_t>(i)], want)
              << "index " << i << ", " << threads << " threads, chunk " << chunk << ", count "
              << count;
        }
      }
}

TEST(ThreadCount, ZeroMeansTheUsableCoresAndANegativeCountIsRefused) {
  EXPECT_GE(usable_cores(), 1);
  EXPECT_EQ(resolve_thread_count(0), usable_cores());
  EXPECT_EQ(resolve_thread_count(1), 1);
  EXPECT_EQ(resolve_thread_count(3), 3);
  EXPECT_THROW(resolve_thread_count(-1), std::invalid_argument);
}

}  // namespace
}  // namespace opshock

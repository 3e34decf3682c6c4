// parallel_for: every item once, in any number of threads; an item's exception reaches the caller. parallel_blocks:
// the blocks depend on the loop's length and their number only.
#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>
#include <thread>
#include <utility>
#include <vector>

#include "genusmap/common/parallel_for.h"

namespace genusmap::test {
namespace {

TEST(ParallelFor, CallsEveryItemOnceWhateverTheLoopsLength) {
  for (size_t n : {0u, 1u, 7u, 1023u, 1024u, 2049u, 100000u}) {
    std::vector<std::atomic<int>> calls(n);
    parallel_for(n, [&](size_t i) { calls[i]++; });
    for (size_t i = 0; i < n; ++i) ASSERT_EQ(calls[i].load(), 1) << n << " items, item " << i;
  }
}

TEST(ParallelFor, ShortLoopsStayOnTheCallersThread) {
  const std::thread::id caller = std::this_thread::get_id();
  std::atomic<int> elsewhere{0};
  parallel_for(100, [&](size_t) { elsewhere += std::this_thread::get_id() != caller; });
  EXPECT_EQ(elsewhere.load(), 0);
}

TEST(ParallelFor, AnItemsExceptionReachesTheCaller) {
  std::atomic<int> done{0};
  EXPECT_THROW(parallel_for(
                   10000,
                   [&](size_t i) {
                     if (i == 9000) throw std::runtime_error("item 9000 failed");
                     done++;
                   },
                   16),
               std::runtime_error);
  EXPECT_GE(done.load(), 1);  // items before the failing one ran
}

TEST(ParallelBlocks, SplitsTheLoopIntoTheSameBlocksWhateverTheNumberOfCores) {
  for (size_t n : {0u, 1u, 5u, 7u, 100000u, 100003u}) {
    std::vector<std::pair<size_t, size_t>> range(8, {1, 0});
    std::vector<std::atomic<int>> calls(8);
    parallel_blocks(
        n, 8,
        [&](size_t b, size_t begin, size_t end) {
          range[b] = {begin, end};
          calls[b]++;
        },
        16);
    const size_t size = (n + 7) / 8;
    for (size_t b = 0; b < 8; ++b) {
      ASSERT_EQ(calls[b].load(), 1) << n << " items, block " << b;
      EXPECT_EQ(range[b].first, std::min(n, b * size)) << n << " items, block " << b;
      EXPECT_EQ(range[b].second, std::min(n, (b + 1) * size)) << n << " items, block " << b;
    }
  }
}

TEST(ParallelBlocks, ABlocksExceptionReachesTheCallerAfterTheOthersRan) {
  std::atomic<int> done{0};
  EXPECT_THROW(parallel_blocks(
                   100000, 4,
                   [&](size_t b, size_t, size_t) {
                     if (b == 3) throw std::invalid_argument("block 3 failed");
                     done++;
                   },
                   16),
               std::invalid_argument);
  EXPECT_EQ(done.load(), 3);
}

}  // namespace
}  // namespace genusmap::test

// parallel_for: every item once, in any number of threads; an item's exception reaches the caller.
#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>
#include <thread>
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

}  // namespace
}  // namespace genusmap::test

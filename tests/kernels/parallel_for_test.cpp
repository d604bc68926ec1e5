// SPDX-License-Identifier: GPL-3.0-or-later
#include "kernels/parallel_for.h"

#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>
#include <string>
#include <vector>

namespace plinth {
namespace {

TEST(ParallelFor, EveryIndexOnceInChunksNoLongerThanTheGrain) {
  std::vector<std::atomic<int>> seen(1000);
  parallel_for(size_t(0), seen.size(), [&](size_t i) { seen[i].fetch_add(1); });
  for (const auto& s : seen) {
    ASSERT_EQ(s.load(), 1);
  }
  std::vector<std::atomic<int>> chunked(1001);
  std::atomic<bool> too_long{false};
  parallel_for_ranges(size_t(0), chunked.size(), size_t(16), [&](const IndexRange<size_t>& r) {
    too_long = too_long || r.end() - r.begin() > 16 || r.end() <= r.begin();
    for (size_t i = r.begin(); i != r.end(); ++i) {
      chunked[i].fetch_add(1);
    }
  });
  EXPECT_FALSE(too_long.load());
  for (const auto& s : chunked) {
    ASSERT_EQ(s.load(), 1);
  }
  // empty and reversed ranges run nothing
  int runs = 0;
  parallel_for(5, 5, [&](int) { ++runs; });
  parallel_for(7, 3, [&](int) { ++runs; });
  EXPECT_EQ(runs, 0);
}

TEST(ParallelFor, ABodysExceptionIsRethrownAfterTheLoop) {
  // every chunk from 10 on throws, so whichever thread first runs one stops the loop (with a
  // single throwing chunk, a thread held off the processor before reaching it let the other
  // thread run every other chunk first, and the count below failed on a loaded machine)
  std::atomic<int> ran{0};
  EXPECT_THROW(
      parallel_for_ranges(0, 100000, 1,
                          [&](const IndexRange<int>& r) {
                            ran.fetch_add(1);
                            if (r.begin() >= 10) {
                              throw std::runtime_error("chunk " + std::to_string(r.begin()));
                            }
                          }),
      std::runtime_error);
  // the loop stopped handing out chunks (TBB cancels, the threads stop taking)
  EXPECT_LT(ran.load(), 100000);
}

}  // namespace
}  // namespace plinth

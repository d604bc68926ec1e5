// SPDX-License-Identifier: GPL-3.0-or-later
#include "kernels/parallel_for.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <string>
#include <thread>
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

TEST(ParallelInvoke, BothRunAtOnceWhenThereAreTwoThreads) {
  // each waits (up to 10 s) for the other to have started: they meet only if they run at once
  std::atomic<int> started{0};
  std::atomic<bool> a_met{false}, b_met{false};
  const auto meet = [&](std::atomic<bool>& met) {
    started.fetch_add(1);
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    while (started.load() < 2 && std::chrono::steady_clock::now() < until) {
      std::this_thread::yield();
    }
    met = started.load() == 2;
  };
  parallel_invoke([&] { meet(a_met); }, [&] { meet(b_met); });
  EXPECT_EQ(started.load(), 2);
  if (parallel_threads() > 1) {
    EXPECT_TRUE(a_met.load());
    EXPECT_TRUE(b_met.load());
  }
}

TEST(ParallelInvoke, AnExceptionIsRethrown) {
  std::atomic<int> ran{0};
  EXPECT_THROW(parallel_invoke([&] { ran.fetch_add(1); },
                               [&] {
                                 ran.fetch_add(1);
                                 throw std::runtime_error("b");
                               }),
               std::runtime_error);
  EXPECT_THROW(parallel_invoke([] { throw std::invalid_argument("a"); }, [] {}),
               std::invalid_argument);
  EXPECT_GE(ran.load(), 1);
}

TEST(ParallelThreads, AGlobalLimitCounts) {
#ifndef PLINTH_STD_THREADS
  const tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
  EXPECT_EQ(parallel_threads(), 1u);
#endif
  EXPECT_GE(parallel_threads(), 1u);
}

}  // namespace
}  // namespace plinth

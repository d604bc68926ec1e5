// SPDX-License-Identifier: GPL-3.0-or-later
#include "kernels/union_find.h"

#include <gtest/gtest.h>

#include <atomic>
#include <memory>
#include <random>
#include <thread>
#include <utility>
#include <vector>

namespace plinth {
namespace {

TEST(DisjointSets, RootIsTheLowestIdWhateverTheOrder) {
  DisjointSets a(6), b(6);
  a.unite(5, 3);
  a.unite(3, 1);
  a.unite(4, 2);
  b.unite(1, 3);
  b.unite(2, 4);
  b.unite(3, 5);
  for (int32_t x = 0; x < 6; ++x) {
    EXPECT_EQ(a.find(x), b.find(x)) << x;
  }
  EXPECT_EQ(a.find(5), 1);
  EXPECT_EQ(a.find(4), 2);
  EXPECT_EQ(a.find(0), 0);
  EXPECT_EQ(a.unite(4, 5), 1);
  EXPECT_EQ(a.find(2), 1);
}

TEST(DisjointSets, UnsetIdsResetByRangeAreSetsOfTheirOwn) {
  // ids left unset, then set in two ranges (as two threads would): the same sets as fresh ones
  DisjointSets a(6, DisjointSets::Unset{});
  a.reset(3, 6);
  a.reset(0, 3);
  for (int32_t x = 0; x < 6; ++x) {
    EXPECT_EQ(a.find(x), x) << x;
  }
  a.unite(5, 1);
  a.attach(4, 2);
  a.reset(0, 1);
  EXPECT_EQ(a.find(5), 1);
  EXPECT_EQ(a.root(4), 2);
  EXPECT_EQ(a.parent(3), 3);
  // a reset range's ids leave their sets
  a.reset(4, 6);
  EXPECT_EQ(a.find(5), 5);
  EXPECT_EQ(a.find(4), 4);
}

TEST(DisjointSets, ConcurrentUnitesGiveTheSerialSets) {
  // two threads join the halves of 400,000 random pairs over 100,000 ids (sets merge across the
  // halves all the time): every id ends under the root a serial run gives it, the lowest id
  const int32_t n = 100000;
  std::mt19937 rng(11);
  std::uniform_int_distribution<int32_t> id(0, n - 1);
  std::vector<std::pair<int32_t, int32_t>> pairs(400000);
  for (auto& [a, b] : pairs) {
    a = id(rng);
    b = id(rng);
  }
  for (int round = 0; round < 3; ++round) {
    DisjointSets serial{size_t(n)}, both{size_t(n)};
    for (const auto& [a, b] : pairs) {
      serial.unite(a, b);
    }
    const auto half = [&](size_t from, size_t to) {
      for (size_t k = from; k < to; ++k) {
        both.concurrent_unite(pairs[k].first, pairs[k].second);
      }
    };
    std::thread other(half, pairs.size() / 2, pairs.size());
    half(0, pairs.size() / 2);
    other.join();
    int32_t differ = 0;
    for (int32_t x = 0; x < n; ++x) {
      differ += serial.find(x) != both.find(x) ? 1 : 0;
    }
    EXPECT_EQ(differ, 0) << "round " << round;
  }
}

TEST(DisjointSets, ConcurrentUnitesOfOneRootKeepBothLinks) {
  // in each of many rounds, released together, one thread joins 3k+2 to 3k and the other 3k+2
  // to 3k+1: they race to link the same root, and a link lost to the race leaves 3k apart from
  // 3k+1
  constexpr int32_t kTriples = 32;
  constexpr int kRounds = 20000;
  std::atomic<int> ready{0}, done{0};
  std::unique_ptr<DisjointSets> sets;
  const auto joins = [&](int32_t low) {
    for (int round = 0; round < kRounds; ++round) {
      // (wait for the round's sets)
      while (ready.load() <= round) {
        std::this_thread::yield();
      }
      for (int32_t k = 0; k < kTriples; ++k) {
        sets->concurrent_unite(3 * k + 2, 3 * k + low);
      }
      done.fetch_add(1);
    }
  };
  std::thread other(joins, 1);
  int64_t apart = 0;
  for (int round = 0; round < kRounds; ++round) {
    sets = std::make_unique<DisjointSets>(size_t(3 * kTriples));
    done.store(0);
    ready.store(round + 1);
    for (int32_t k = 0; k < kTriples; ++k) {
      sets->concurrent_unite(3 * k + 2, 3 * k);
    }
    done.fetch_add(1);
    while (done.load() < 2) {
      std::this_thread::yield();
    }
    for (int32_t k = 0; k < kTriples; ++k) {
      apart += sets->find(3 * k) != sets->find(3 * k + 1) || sets->find(3 * k + 2) != 3 * k;
    }
  }
  other.join();
  EXPECT_EQ(apart, 0);
}

}  // namespace
}  // namespace plinth

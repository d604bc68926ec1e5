// SPDX-License-Identifier: GPL-3.0-or-later
#include "kernels/radix_queue.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <queue>
#include <random>
#include <string>
#include <vector>

namespace plinth {
namespace {

// `keys` queued, then popped until none is left, each pop (and the top before it) checked
// against a binary heap's; after each pop the keys pushes(popped key, pops so far) returns (none
// below the popped key) go into both. Returns the number of pops
template <typename Pushes>
int pops_match_a_heap(const std::vector<RadixKey>& keys, const Pushes& pushes,
                      const std::string& what) {
  RadixQueue queue;
  queue.assign(keys);
  std::priority_queue<RadixKey, std::vector<RadixKey>,
                      decltype([](auto& a, auto& b) { return b < a; })>
      heap(keys.begin(), keys.end());
  int pops = 0;
  while (!heap.empty()) {
    EXPECT_FALSE(queue.empty()) << what << ", pop " << pops;
    if (queue.empty()) {
      return pops;
    }
    EXPECT_EQ(queue.top(), heap.top()) << what << ", pop " << pops;
    const RadixKey k = queue.pop();
    EXPECT_EQ(k, heap.top()) << what << ", pop " << pops;
    if (k != heap.top()) {
      return pops;
    }
    heap.pop();
    ++pops;
    for (const RadixKey& up : pushes(k, pops)) {
      queue.push(up);
      heap.push(up);
    }
  }
  EXPECT_TRUE(queue.empty()) << what;
  return pops;
}

// a random workload of the clustering's kind: keys in, then pops, each followed now and then by
// pushes of keys above the one just popped
TEST(RadixQueue, PopsInTheOrderOfABinaryHeapUnderMonotonePushes) {
  std::mt19937_64 rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<RadixKey> keys;
    // few distinct high words, so many keys tie on hi and are ordered by lo
    const uint64_t spread = trial % 2 ? 16 : uint64_t(1) << 62;
    for (int i = 0; i < 2000; ++i) {
      keys.push_back({rng() % spread, rng() % 64});
    }
    // pushes at or above the popped key: equal, same hi, or higher hi
    const auto pushes = [&](const RadixKey& k, int pops) {
      std::vector<RadixKey> ups;
      for (uint64_t n = rng() % 3; n > 0; --n) {
        RadixKey up = k;
        switch (rng() % 3) {
          case 0:
            break;
          case 1:
            up.lo += rng() % 1000;
            break;
          default:
            up.hi += 1 + rng() % spread;
            up.lo = rng();
        }
        if (pops < 10000) {
          ups.push_back(up);
        }
      }
      return ups;
    };
    EXPECT_GE(pops_match_a_heap(keys, pushes, "trial " + std::to_string(trial)), 2000);
  }
}

// keys that first differ at each of the 32 hexadecimal digits in turn: more of them than the
// front takes, so each group is spread digit by digit down to its last, with pushes above the key
// just popped that differ from it only in those low digits
TEST(RadixQueue, KeysDifferingFromEachDigitDownComeOutInOrder) {
  std::mt19937_64 rng(11);
  for (int digit = 0; digit < 32; ++digit) {
    // random bits at and below the digit, the rest of the key shared
    const int low_bits = 4 * (digit + 1);
    const auto ones = [](int bits) {
      return bits >= 64 ? ~uint64_t(0) : bits <= 0 ? 0 : (uint64_t(1) << bits) - 1;
    };
    const RadixKey mask{ones(low_bits - 64), ones(low_bits)};
    const RadixKey base{rng(), rng()};
    const auto vary = [&](const RadixKey& k) {
      return RadixKey{(k.hi & ~mask.hi) | (rng() & mask.hi), (k.lo & ~mask.lo) | (rng() & mask.lo)};
    };
    std::vector<RadixKey> keys;
    for (size_t i = 0; i < 6 * RadixQueue::kFrontSize; ++i) {
      keys.push_back(vary(base));
    }
    // (a few equal keys too)
    keys.push_back(keys[0]);
    keys.push_back(keys[1]);
    // now and then a key above the popped one, in the same low digits
    const auto pushes = [&](const RadixKey& k, int pops) {
      const RadixKey up = vary(k);
      return pops < 2000 && pops % 3 == 0 && !(up < k) ? std::vector<RadixKey>{up}
                                                       : std::vector<RadixKey>{};
    };
    EXPECT_GE(pops_match_a_heap(keys, pushes, "digit " + std::to_string(digit)), int(keys.size()));
  }
}

// a few keys far below the others (as the clustering's pairs of cost 0), where the assign's
// sample does not look: they wait below its reference, and keys pushed between them and it once
// they are all popped (the front empty) still come out before the rest
TEST(RadixQueue, KeysBelowTheSampledReferenceAndPushesBetweenComeOutFirst) {
  std::mt19937_64 rng(5);
  // the least of the others first, where the sample takes it as its reference
  std::vector<RadixKey> keys = {{1000, 0}};
  for (int i = 1; i < 2000; ++i) {
    keys.push_back({1000 + rng() % 1000, 1 + rng() % 1000});
  }
  // (the sample takes every 31st key from the first: these five it passes over)
  for (uint64_t lo = 0; lo < 5; ++lo) {
    keys.insert(keys.begin() + 1 + std::ptrdiff_t(lo), RadixKey{0, lo});
  }
  ASSERT_EQ(keys.size() / RadixQueue::kSample, 31u);
  const auto pushes = [](const RadixKey& k, int) {
    return k == RadixKey{0, 4} ? std::vector<RadixKey>{{0, 60}, {0, 50}, {999, 7}}
                               : std::vector<RadixKey>{};
  };
  EXPECT_EQ(pops_match_a_heap(keys, pushes, "outliers"), int(keys.size()) + 3);
}

TEST(RadixQueue, TheLargestKeysComeOutLast) {
  RadixQueue queue;
  const uint64_t top = ~uint64_t(0);
  queue.assign({{top, top}, {0, 1}, {top, 0}, {1, 0}});
  EXPECT_EQ(queue.pop(), (RadixKey{0, 1}));
  EXPECT_EQ(queue.pop(), (RadixKey{1, 0}));
  queue.push({top, 5});
  EXPECT_EQ(queue.pop(), (RadixKey{top, 0}));
  EXPECT_EQ(queue.pop(), (RadixKey{top, 5}));
  EXPECT_EQ(queue.pop(), (RadixKey{top, top}));
  EXPECT_TRUE(queue.empty());
}

// the front: more equal keys than it takes at once, then keys pushed between the front's keys
TEST(RadixQueue, ManyEqualKeysAndPushesIntoTheFrontComeOutInOrder) {
  RadixQueue queue;
  std::vector<RadixKey> keys(3 * RadixQueue::kFrontSize, RadixKey{5, 5});
  keys.push_back({5, 9});
  keys.push_back({7, 0});
  queue.assign(keys);
  for (size_t i = 0; i < 3 * RadixQueue::kFrontSize; ++i) {
    ASSERT_EQ(queue.pop(), (RadixKey{5, 5})) << "pop " << i;
  }
  // {5, 9} and {7, 0} wait; pushes below, between and above them
  queue.push({5, 6});
  queue.push({6, 0});
  queue.push({8, 1});
  queue.push({5, 9});
  const std::vector<RadixKey> expected = {{5, 6}, {5, 9}, {5, 9}, {6, 0}, {7, 0}, {8, 1}};
  for (const RadixKey& k : expected) {
    ASSERT_FALSE(queue.empty());
    EXPECT_EQ(queue.top(), k);
    EXPECT_EQ(queue.pop(), k);
  }
  EXPECT_TRUE(queue.empty());

  // a few keys sorted into the front at once; keys pushed at or below its largest go into it
  queue.assign({{1, 5}, {1, 1}, {1, 3}});
  EXPECT_EQ(queue.pop(), (RadixKey{1, 1}));
  queue.push({1, 4});
  queue.push({1, 2});
  queue.push({1, 6});
  queue.push({1, 5});
  for (const RadixKey& k : std::vector<RadixKey>{{1, 2}, {1, 3}, {1, 4}, {1, 5}, {1, 5}, {1, 6}}) {
    EXPECT_EQ(queue.pop(), k);
  }
  EXPECT_TRUE(queue.empty());
}

}  // namespace
}  // namespace plinth

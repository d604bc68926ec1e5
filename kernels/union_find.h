// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <numeric>
#include <utility>

namespace plinth {

/// Disjoint sets over ids 0..n-1 where a set's root is its lowest id (through unite and
/// concurrent_unite), so results never depend on the order of unions; attach lets its caller
/// choose the root. Path halving keeps finds near O(1).
class DisjointSets {
 public:
  explicit DisjointSets(size_t n) : parent_(std::make_unique_for_overwrite<int32_t[]>(n)) {
    reset(0, int32_t(n));
  }

  /// Leaves the ids unset; they must be made sets of their own by reset before any other call
  /// reads them. So that each thread can set the ids it will work on: the entries are then in
  /// its own cache, not in that of the thread that made the sets.
  struct Unset {};
  DisjointSets(size_t n, Unset) : parent_(std::make_unique_for_overwrite<int32_t[]>(n)) {}

  /// Each id in [begin, end) a set of its own.
  void reset(int32_t begin, int32_t end) {
    std::iota(parent_.get() + begin, parent_.get() + end, begin);
  }

  /// The root of x's set (its lowest id, but where attach chose another). An entry is written only
  /// when halving changes it: a store of the same value still takes its cache line from other
  /// threads' caches, and most finds meet a face whose parent is already the root.
  int32_t find(int32_t x) { return find_halving<false>(x); }

  /// find, safe beside concurrent_unite (see there).
  int32_t concurrent_find(int32_t x) { return find_halving<true>(x); }

  /// The root of x's set, without shortening paths (safe beside other readers).
  int32_t root(int32_t x) const {
    while (parent_[size_t(x)] != x) {
      x = parent_[size_t(x)];
    }
    return x;
  }

  /// x's parent (x itself at a root): the first step towards its root, for fetching ahead.
  int32_t parent(int32_t x) const { return parent_[size_t(x)]; }

  /// Join the sets of a and b; returns the joined set's root.
  int32_t unite(int32_t a, int32_t b) {
    a = find(a);
    b = find(b);
    if (a != b) {
      parent_[size_t(std::max(a, b))] = std::min(a, b);
    }
    return std::min(a, b);
  }

  /// Join the set rooted at `child` into the set rooted at `root` (both must be roots).
  void attach(int32_t child, int32_t root) { parent_[size_t(child)] = root; }

  /// unite, safe beside other threads' concurrent_unite calls (and nothing else) on the same
  /// sets: a root is linked under the other by a compare-and-swap that fails if it was linked
  /// meanwhile (then both are found again). Links only ever point to lower ids, so the sets and
  /// their roots (the lowest ids) come out the same in any order; paths are halved by relaxed
  /// stores, which may only put an older ancestor back.
  int32_t concurrent_unite(int32_t a, int32_t b) {
    for (;;) {
      a = concurrent_find(a);
      b = concurrent_find(b);
      if (a == b) {
        return a;
      }
      if (a > b) {
        std::swap(a, b);
      }
      // (b, the higher root, under a)
      int32_t expected = b;
      if (std::atomic_ref<int32_t>(parent_[size_t(b)])
              .compare_exchange_strong(expected, a, std::memory_order_relaxed)) {
        return a;
      }
    }
  }

 private:
  // find with path halving; kAtomic: its loads and stores relaxed atomics (concurrent_unite)
  template <bool kAtomic>
  int32_t find_halving(int32_t x) {
    const auto parent = [&](int32_t y) {
      if constexpr (kAtomic) {
        return std::atomic_ref<int32_t>(parent_[size_t(y)]).load(std::memory_order_relaxed);
      } else {
        return parent_[size_t(y)];
      }
    };
    for (int32_t p = parent(x); p != x; p = parent(x)) {
      const int32_t g = parent(p);
      if (g == p) {
        return p;  // x's parent is the root
      }
      if constexpr (kAtomic) {
        std::atomic_ref<int32_t>(parent_[size_t(x)]).store(g, std::memory_order_relaxed);
      } else {
        parent_[size_t(x)] = g;
      }
      x = g;
    }
    return x;
  }

  std::unique_ptr<int32_t[]> parent_;
};

}  // namespace plinth

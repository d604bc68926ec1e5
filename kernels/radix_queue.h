// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace plinth {

/// A 128-bit priority key, compared as (hi, lo), both unsigned.
struct RadixKey {
  uint64_t hi = 0, lo = 0;

  friend bool operator<(const RadixKey& a, const RadixKey& b) {
    return a.hi != b.hi ? a.hi < b.hi : a.lo < b.lo;
  }
  friend bool operator==(const RadixKey& a, const RadixKey& b) = default;
};

/// A min-priority queue of 128-bit keys for monotone use (a radix heap, after Ahuja, Mehlhorn,
/// Orlin and Tarjan): every key pushed must be at least the last key popped. Keys sit in 129
/// buckets by the highest bit in which they differ from that last key; a pop that empties the
/// lowest bucket takes the least key of the next non-empty one and spreads that bucket over the
/// buckets below. Each key moves down a few times at most, over contiguous arrays, where a
/// binary heap compares along a path of log n random slots on every pop.
///
/// Pops come out in ascending key order; equal keys are interchangeable (a key is the whole
/// item), so the order is fully determined by the keys pushed.
class RadixQueue {
 public:
  /// Queue the keys of `keys` (any order); the queue must be empty.
  void assign(const std::vector<RadixKey>& keys) {
    last_ = {};
    for (const RadixKey& k : keys) {
      put(k);
    }
    size_ = keys.size();
  }

  /// Queue key k; k must not be below the last key popped.
  void push(const RadixKey& k) {
    put(k);
    ++size_;
  }

  /// Whether no key waits.
  bool empty() const { return size_ == 0; }

  /// The least key waiting (the queue must not be empty).
  const RadixKey& top() {
    settle();
    return buckets_[0].back();
  }

  /// Take the least key out (the queue must not be empty).
  RadixKey pop() {
    settle();
    const RadixKey k = buckets_[0].back();
    buckets_[0].pop_back();
    if (buckets_[0].empty()) {
      full_[0] &= ~uint64_t(1);
    }
    --size_;
    return k;
  }

 private:
  // the bucket of key k: 0 if it equals the last key popped, else one more than the position of
  // the highest bit where they differ
  size_t bucket(const RadixKey& k) const {
    if (const uint64_t x = k.hi ^ last_.hi) {
      return size_t(128 - std::countl_zero(x));
    }
    const uint64_t x = k.lo ^ last_.lo;
    return x ? size_t(64 - std::countl_zero(x)) : 0;
  }

  // make the least key the last one, in bucket 0, when bucket 0 is empty
  void settle() {
    if (!buckets_[0].empty()) {
      return;
    }
    // the lowest non-empty bucket holds the least keys
    size_t i = 0;
    while (full_[i / 64] == 0) {
      i += 64;
    }
    i += size_t(std::countr_zero(full_[i / 64]));
    std::vector<RadixKey>& from = buckets_[i];
    RadixKey least = from[0];
    for (const RadixKey& k : from) {
      if (k < least) {
        least = k;
      }
    }
    // spread it below: every key of it now differs from the new last key in a lower bit
    last_ = least;
    full_[i / 64] &= ~(uint64_t(1) << (i % 64));
    for (const RadixKey& k : from) {
      put(k);
    }
    from.clear();
  }

  // file key k in its bucket
  void put(const RadixKey& k) {
    const size_t b = bucket(k);
    buckets_[b].push_back(k);
    full_[b / 64] |= uint64_t(1) << (b % 64);
  }

  std::array<std::vector<RadixKey>, 129> buckets_;
  std::array<uint64_t, 3> full_{};  // bit b: bucket b holds keys
  RadixKey last_;
  size_t size_ = 0;
};

}  // namespace plinth

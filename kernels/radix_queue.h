// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <algorithm>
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
/// Orlin and Tarjan, with 16-way buckets): every key pushed must be at least the last key
/// popped. A key is read as 32 hexadecimal digits; it sits in the bucket of the highest digit in
/// which it differs from a reference key (at or below every key in the buckets) and of its value
/// there, or in bucket 0 when it equals the reference. Buckets order as their keys do (a lower
/// digit first, then a lower value), so the lowest non-empty bucket holds the least keys. When
/// that bucket is spread below its least key, its keys all share that key's digits down to the
/// bucket's, so they move at least one digit down: each key moves a few times at most, over
/// contiguous arrays, where a binary heap compares along a path of log n random slots on every
/// pop. (Buckets by the highest differing bit, 129 of them, moved each key more often: the YCB
/// mug's queue operations of one clustering, replayed, took 2.4-2.5 ms against 2.0 ms.)
///
/// The least few keys wait apart, sorted, in the front: when the lowest non-empty bucket holds at
/// most kFrontSize keys, they are sorted into the front at once (pops then take them in turn)
/// instead of being spread over the buckets below once per pop; a larger bucket is spread as in
/// the plain radix heap. A key pushed at or below the reference (the front's largest, the last
/// key popped, or an assign's, below) goes into the front, in order.
///
/// An assign takes as its reference the least of kSample keys taken evenly through its input, and
/// the keys below it start in the front. From the least key itself, a few outliers (the YCB mug's
/// handful of pairs of cost 0) put every other key in one bucket of the highest digit, spread
/// whole, then again a digit down, before any key was near its place: the mug's spreads moved
/// keys 146k times from the least key, 119k times from the sample's.
///
/// Pops come out in ascending key order; equal keys are interchangeable (a key is the whole
/// item), so the order is fully determined by the keys pushed.
class RadixQueue {
 public:
  /// The most keys a bucket may hold to be sorted into the front whole.
  static constexpr size_t kFrontSize = 64;
  /// How many keys, taken evenly through its input, an assign takes the least of as its
  /// reference.
  static constexpr size_t kSample = 64;

  /// Queue the keys of `keys` (any order); the queue must be empty. (An emptied queue keeps its
  /// buckets' room for the next assign.)
  void assign(const std::vector<RadixKey>& keys) {
    front_.clear();
    size_ = keys.size();
    if (keys.empty()) {
      last_ = {};
      return;
    }
    // the reference: the least of the sample, so that most keys go straight to the bucket of
    // their highest digit apart from it (from zero, the keys of costs of one binade would all
    // share a bucket, spread whole at the first pop)
    const size_t stride = std::max<size_t>(1, keys.size() / kSample);
    last_ = keys[0];
    for (size_t i = stride; i < keys.size(); i += stride) {
      if (keys[i] < last_) {
        last_ = keys[i];
      }
    }
    // the keys below it (about one in kSample, more where the sample missed a low tail) into the
    // front, sorted, the others into their buckets
    for (const RadixKey& k : keys) {
      if (k < last_) {
        front_.push_back(k);
      } else {
        put(k);
      }
    }
    std::sort(front_.begin(), front_.end(), descending);
  }

  /// The keys the queue has room for without allocating (its buckets' and front's capacities).
  size_t capacity() const {
    size_t n = front_.capacity();
    for (const std::vector<RadixKey>& b : buckets_) {
      n += b.capacity();
    }
    return n;
  }

  /// Queue key k; k must not be below the last key popped.
  void push(const RadixKey& k) {
    // at or below the reference, below every key in the buckets: into the front, in order, even
    // an empty one (after an assign, a key between the last popped and the reference)
    if (!(last_ < k)) {
      front_.insert(std::upper_bound(front_.begin(), front_.end(), k, descending), k);
    } else {
      put(k);
    }
    ++size_;
  }

  /// Whether no key waits.
  bool empty() const { return size_ == 0; }

  /// The least key waiting (the queue must not be empty).
  const RadixKey& top() {
    settle();
    return front_.back();
  }

  /// Take the least key out (the queue must not be empty).
  RadixKey pop() {
    settle();
    const RadixKey k = front_.back();
    front_.pop_back();
    --size_;
    return k;
  }

 private:
  // the front's order, its least key last (a function object, so that the sorts inline it)
  struct Descending {
    bool operator()(const RadixKey& a, const RadixKey& b) const { return b < a; }
  };
  static constexpr Descending descending{};

  static constexpr int kDigitBits = 4;
  // (whole digits only: the highest one's buckets must lie inside the array)
  static_assert(128 % kDigitBits == 0);
  static constexpr size_t kRadix = size_t(1) << kDigitBits;
  static constexpr size_t kBuckets = 1 + (128 / kDigitBits) * kRadix;

  // the bucket of key k: 0 if it equals the reference key, else 1 + kRadix d + v for the
  // highest digit d where they differ and k's value v there
  size_t bucket(const RadixKey& k) const {
    // the highest bit where they differ
    int bit;
    if (const uint64_t x = k.hi ^ last_.hi) {
      bit = 127 - std::countl_zero(x);
    } else if (const uint64_t y = k.lo ^ last_.lo) {
      bit = 63 - std::countl_zero(y);
    } else {
      return 0;
    }
    // its digit, and k's value there
    const int digit = bit / kDigitBits;
    const int shift = digit * kDigitBits;
    const uint64_t value = (shift >= 64 ? k.hi >> (shift - 64) : k.lo >> shift) & (kRadix - 1);
    return 1 + size_t(digit) * kRadix + size_t(value);
  }

  // fill the front from the lowest non-empty bucket when it is empty (the test inline, at every
  // top and pop; the refill, about one pop in seven on the YCB mug, out of line)
  void settle() {
    if (front_.empty()) {
      refill();
    }
  }

  // fill the empty front from the lowest non-empty bucket
  [[gnu::noinline]] void refill() {
    for (;;) {
      // the lowest non-empty bucket holds the least keys
      size_t i = 0;
      while (full_[i / 64] == 0) {
        i += 64;
      }
      i += size_t(std::countr_zero(full_[i / 64]));
      std::vector<RadixKey>& from = buckets_[i];
      full_[i / 64] &= ~(uint64_t(1) << (i % 64));
      if (from.size() <= kFrontSize || i == 0) {
        // few (or all equal to the reference): sorted into the front, its largest the new
        // reference (it shares the old one's digits above the bucket's, and every key left in
        // the buckets differs from it in the same highest digit, with the same value there, as
        // from the old one)
        front_.assign(from.begin(), from.end());
        std::sort(front_.begin(), front_.end(), descending);
        last_ = front_.front();
        from.clear();
        return;
      }
      // many: spread below the least of them, which becomes the reference
      RadixKey least = from[0];
      for (const RadixKey& k : from) {
        if (k < least) {
          least = k;
        }
      }
      last_ = least;
      for (const RadixKey& k : from) {
        put(k);
      }
      from.clear();
    }
  }

  // file key k in its bucket
  void put(const RadixKey& k) {
    const size_t b = bucket(k);
    buckets_[b].push_back(k);
    full_[b / 64] |= uint64_t(1) << (b % 64);
  }

  std::array<std::vector<RadixKey>, kBuckets> buckets_;
  std::array<uint64_t, (kBuckets + 63) / 64> full_{};  // bit b: bucket b holds keys
  std::vector<RadixKey> front_;  // the least keys, descending, all at or below last_
  // the reference key: the front's largest, or the last popped, or the sample's least (at or
  // above the front's keys) after an assign
  RadixKey last_;
  size_t size_ = 0;
};

}  // namespace plinth

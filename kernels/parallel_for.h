// SPDX-License-Identifier: GPL-3.0-or-later
// The project's parallel loops. They run on TBB's work-stealing pool; in a ThreadSanitizer build
// (PLINTH_STD_THREADS) on plain std::threads instead, whose hand-offs TSan sees: Debian's TBB is
// not instrumented, so TSan cannot see its scheduler synchronize and would report races in
// every loop. The loops' bodies, and what they share, are the same in both.
#pragma once

#include <tbb/blocked_range.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace plinth {

/// A chunk [begin(), end()) of a parallel loop's indices.
template <typename T>
struct IndexRange {
  T lo, hi;
  T begin() const { return lo; }
  T end() const { return hi; }
};

/// The threads the parallel loops may use here: the pool's arena within any
/// tbb::global_control limit (this_task_arena::max_concurrency() alone ignores such a limit); in
/// the TSan build, the plain threads each loop starts.
inline size_t parallel_threads() {
#ifdef PLINTH_STD_THREADS
  return std::max(2u, std::thread::hardware_concurrency());
#else
  return std::min(size_t(tbb::this_task_arena::max_concurrency()),
                  tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism));
#endif
}

/// body(range) over chunks covering [begin, end), none longer than `grain`, in parallel. An
/// exception from a body stops the loop handing out chunks and is rethrown after it.
template <typename T, typename Body>
void parallel_for_ranges(T begin, T end, T grain, const Body& body) {
#ifdef PLINTH_STD_THREADS
  if (end <= begin) {
    return;
  }
  grain = std::max<T>(grain, T(1));
  std::atomic<T> next{begin};
  std::atomic<bool> failed{false};
  std::exception_ptr error;
  std::mutex error_mutex;
  // each thread takes the next chunk until none is left
  const auto work = [&] {
    while (!failed.load()) {
      const T lo = next.fetch_add(grain);
      if (lo >= end) {
        return;
      }
      try {
        body(IndexRange<T>{lo, std::min<T>(end, T(lo + grain))});
      } catch (...) {
        const std::lock_guard<std::mutex> lock(error_mutex);
        if (!error) {
          error = std::current_exception();
        }
        failed.store(true);
      }
    }
  };
  const size_t threads = parallel_threads();
  std::vector<std::thread> pool;
  for (size_t k = 1; k < threads; ++k) {
    pool.emplace_back(work);
  }
  work();
  for (std::thread& t : pool) {
    t.join();
  }
  if (error) {
    std::rethrow_exception(error);
  }
#else
  // (the simple partitioner splits every range down to the grain)
  tbb::parallel_for(
      tbb::blocked_range<T>(begin, end, std::max<T>(grain, T(1))),
      [&](const tbb::blocked_range<T>& r) {
        body(IndexRange<T>{r.begin(), r.end()});
      },
      tbb::simple_partitioner());
#endif
}

/// body(i) for every i in [begin, end), in parallel (exceptions as parallel_for_ranges).
template <typename T, typename Body>
void parallel_for(T begin, T end, const Body& body) {
#ifdef PLINTH_STD_THREADS
  parallel_for_ranges(begin, end, T(1), [&](const IndexRange<T>& r) {
    for (T i = r.begin(); i != r.end(); ++i) {
      body(i);
    }
  });
#else
  tbb::parallel_for(begin, end, body);
#endif
}

/// a() and b() at once, on two threads when there are (else one after the other). An exception
/// from either is rethrown after the call's work has stopped (on TBB the other function may then
/// not have run at all).
template <typename A, typename B>
void parallel_invoke(const A& a, const B& b) {
#ifdef PLINTH_STD_THREADS
  std::exception_ptr b_error;
  std::thread other([&] {
    try {
      b();
    } catch (...) {
      b_error = std::current_exception();
    }
  });
  try {
    a();
  } catch (...) {
    other.join();
    throw;
  }
  other.join();
  if (b_error) {
    std::rethrow_exception(b_error);
  }
#else
  tbb::parallel_invoke(a, b);
#endif
}

}  // namespace plinth

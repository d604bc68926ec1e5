// SPDX-License-Identifier: GPL-3.0-or-later
// Statistics of call times, for the benchmarks that time each call on its own.
#pragma once

#include <algorithm>
#include <cstddef>
#include <vector>

namespace plinth::bench {

/// The q-quantile (q in [0, 1]) of some call times by the nearest rank: the time at rank
/// floor(q n) of n in ascending order (the largest for q = 1); 0 for no times.
inline double quantile(std::vector<double> times, double q) {
  if (times.empty()) {
    return 0;
  }
  const size_t k = std::min(times.size() - 1, size_t(q * double(times.size())));
  std::nth_element(times.begin(), times.begin() + std::ptrdiff_t(k), times.end());
  return times[k];
}

}  // namespace plinth::bench

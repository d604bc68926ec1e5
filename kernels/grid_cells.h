// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cmath>
#include <vector>

namespace plinth {

/// The cells of side `spacing` that a range of `length` needs: length / spacing rounded up, but
/// a ratio within rounding (1e-9) of a whole number is that number. A square footprint's side
/// over its own twelfth is 12 whichever way the division rounds, so a grid sized by it does not
/// change with the last bit of a pose.
inline int grid_cells(double length, double spacing) {
  return int(std::ceil(length / spacing - 1e-9));
}

/// The centres of n equal cells over [lo, hi]: lo + (i + 0.5) / n (hi - lo) for i in [0, n),
/// each a hair inside the range's ends.
inline std::vector<double> cell_centres(double lo, double hi, int n) {
  std::vector<double> centres(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    centres[static_cast<size_t>(i)] = lo + (i + 0.5) / n * (hi - lo);
  }
  return centres;
}

}  // namespace plinth

// SPDX-License-Identifier: GPL-3.0-or-later
#include "kernels/grid_cells.h"

#include <gtest/gtest.h>

#include <random>

namespace plinth {
namespace {

TEST(GridCells, AWholeRatioIsThatNumberWhicheverWayItRounds) {
  // a range over its own twelfth, and the same range a few last bits longer or shorter (as
  // another pose's arithmetic gives it): 12 cells each time, where a plain ceil gives 13 for
  // some of them
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> length(1e-3, 2.0);
  int plain_thirteen = 0;
  for (int k = 0; k < 2000; ++k) {
    const double l = length(rng);
    const double spacing = l / 12.0;
    for (const double nudged : {l, std::nextafter(l, 0.0), std::nextafter(l, 10.0)}) {
      EXPECT_EQ(grid_cells(nudged, spacing), 12) << l;
      plain_thirteen += std::ceil(nudged / spacing) == 13 ? 1 : 0;
    }
    // anything clearly longer needs the next cell; clearly shorter, not
    EXPECT_EQ(grid_cells(l * (1 + 1e-6), spacing), 13);
    EXPECT_EQ(grid_cells(l * (1 - 1e-6), spacing), 12);
  }
  EXPECT_GT(plain_thirteen, 0);  // the trap is real
  EXPECT_EQ(grid_cells(0.0, 1.0), 0);
}

}  // namespace
}  // namespace plinth

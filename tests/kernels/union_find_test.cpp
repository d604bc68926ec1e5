// SPDX-License-Identifier: GPL-3.0-or-later
#include "kernels/union_find.h"

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace plinth

// SPDX-License-Identifier: GPL-3.0-or-later
#include "kernels/weld_vertices.h"

#include <gtest/gtest.h>

namespace plinth {
namespace {

TEST(WeldVertices, ExactDuplicatesMergeIntoTheFirst) {
  MatX3d V(5, 3);
  V << 0, 0, 0, 1, 0, 0, 0, 0, 0, 1, 0, 0, -0.0, 0, 0;
  const WeldResult w = weld_vertices(V, 0.0);
  ASSERT_EQ(w.V.rows(), 2);
  EXPECT_EQ(w.old_to_new, (std::vector<int32_t>{0, 1, 0, 1, 0}));
}

TEST(WeldVertices, ToleranceJoinsNearAndKeepsFar) {
  MatX3d V(4, 3);
  V << 0, 0, 0, 0.0009, 0, 0, 0.0021, 0, 0, 0, 0.0011, 0;
  const WeldResult w = weld_vertices(V, 0.001);
  // 0.0009 joins vertex 0; 0.0021 and (0, 0.0011) are farther than 1 mm from every kept vertex
  EXPECT_EQ(w.old_to_new, (std::vector<int32_t>{0, 0, 1, 2}));
  EXPECT_EQ(w.V.rows(), 3);
  EXPECT_EQ(w.V.row(0), V.row(0));
}

TEST(WeldVertices, NeighbouringCellsAreSearched) {
  // two points 0.4 tolerances apart on either side of a cell boundary
  MatX3d V(2, 3);
  V << 0.98, 0.0, 0.0, 1.02, 0.0, 0.0;
  const WeldResult w = weld_vertices(V, 0.1);
  EXPECT_EQ(w.V.rows(), 1);
}

TEST(WeldVertices, ResultDependsOnlyOnInputOrder) {
  // a dense jittered line: each run must give the same map
  MatX3d V(1000, 3);
  for (int i = 0; i < 1000; ++i) {
    V.row(i) << 0.0007 * i, 0.0003 * (i % 7), -0.0002 * (i % 3);
  }
  const WeldResult a = weld_vertices(V, 0.001);
  const WeldResult b = weld_vertices(V, 0.001);
  EXPECT_EQ(a.old_to_new, b.old_to_new);
  // every vertex is within tolerance of its representative
  for (int i = 0; i < 1000; ++i) {
    EXPECT_LE((V.row(i) - a.V.row(a.old_to_new[size_t(i)])).cwiseAbs().maxCoeff(), 0.001);
  }
  EXPECT_LT(a.V.rows(), 1000);
}

}  // namespace
}  // namespace plinth

// SPDX-License-Identifier: GPL-3.0-or-later
#include "kernels/weld_vertices.h"

#include <gtest/gtest.h>

#include <random>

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

TEST(WeldVertices, EachVertexJoinsTheFirstKeptWithinToleranceAsABruteForceSearchFinds) {
  // clumps of points jittered by up to 1.5 tolerances, so many pairs lie near the tolerance and
  // near cell boundaries, on both sides of zero
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> centre(-0.05, 0.05), jitter(-0.0015, 0.0015);
  MatX3d V(3000, 3);
  for (int i = 0; i < 3000; i += 10) {
    const Eigen::Vector3d c(centre(rng), centre(rng), centre(rng));
    for (int k = i; k < i + 10; ++k) {
      V.row(k) = (c + Eigen::Vector3d(jitter(rng), jitter(rng), jitter(rng))).transpose();
    }
  }
  const double tolerance = 0.001;
  const WeldResult w = weld_vertices(V, tolerance);
  // the definition, in O(n^2): each vertex joins the earliest kept one within tolerance
  std::vector<int32_t> kept, expected(3000);
  for (int i = 0; i < 3000; ++i) {
    int32_t match = -1;
    for (size_t k = 0; k < kept.size() && match < 0; ++k) {
      if ((V.row(i) - V.row(kept[k])).cwiseAbs().maxCoeff() <= tolerance) {
        match = int32_t(k);
      }
    }
    if (match < 0) {
      match = int32_t(kept.size());
      kept.push_back(i);
    }
    expected[size_t(i)] = match;
  }
  EXPECT_EQ(w.old_to_new, expected);
  ASSERT_EQ(size_t(w.V.rows()), kept.size());
  EXPECT_LT(kept.size(), size_t(2000));  // (the clumps did weld)
}

}  // namespace
}  // namespace plinth

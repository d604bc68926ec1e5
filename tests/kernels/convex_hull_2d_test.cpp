// SPDX-License-Identifier: GPL-3.0-or-later
#include "kernels/convex_hull_2d.h"

#include <gtest/gtest.h>

#include <random>

namespace plinth {
namespace {

double cross(const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
}

TEST(ConvexHull2d, SquareWithInnerAndEdgePoints) {
  const std::vector<Eigen::Vector2d> hull =
      convex_hull_2d({{0, 0}, {1, 0}, {1, 1}, {0, 1}, {0.5, 0.5}, {0.5, 0}, {0, 0}});
  ASSERT_EQ(hull.size(), 4u);
  EXPECT_EQ(hull[0], Eigen::Vector2d(0, 0));
  EXPECT_NEAR(polygon_area(hull), 1.0, 1e-15);  // counter-clockwise
}

TEST(ConvexHull2d, RandomPointsAreAllInsideAConvexCounterClockwiseHull) {
  std::mt19937 rng(7);
  std::normal_distribution<double> g(0, 1);
  std::vector<Eigen::Vector2d> pts(2000);
  for (auto& p : pts) {
    p = {g(rng), g(rng)};
  }
  const std::vector<Eigen::Vector2d> hull = convex_hull_2d(pts);
  ASSERT_GE(hull.size(), 3u);
  for (size_t i = 0; i < hull.size(); ++i) {
    const Eigen::Vector2d& a = hull[i];
    const Eigen::Vector2d& b = hull[(i + 1) % hull.size()];
    // strictly convex corners
    EXPECT_GT(cross(a, b, hull[(i + 2) % hull.size()]), 0);
    // every point on the inner side of every edge
    for (const auto& p : pts) {
      ASSERT_GE(cross(a, b, p), -1e-12);
    }
  }
}

TEST(ConvexHull2d, DegenerateInputs) {
  EXPECT_EQ(convex_hull_2d({}).size(), 0u);
  EXPECT_EQ(convex_hull_2d({{1, 1}, {1, 1}}).size(), 1u);
  const auto line = convex_hull_2d({{0, 0}, {1, 1}, {2, 2}, {3, 3}});
  ASSERT_EQ(line.size(), 2u);
  EXPECT_EQ(line[1], Eigen::Vector2d(3, 3));
}

}  // namespace
}  // namespace plinth

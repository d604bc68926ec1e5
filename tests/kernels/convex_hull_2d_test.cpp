// SPDX-License-Identifier: GPL-3.0-or-later
#include "kernels/convex_hull_2d.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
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

TEST(ConvexHull2d, TheInnerPointFilterDropsMostOfACloudAndChangesNoHull) {
  std::mt19937 rng(11);
  std::normal_distribution<double> g(0, 1);
  std::uniform_real_distribution<double> unit(-1, 1);
  std::vector<std::vector<Eigen::Vector2d>> sets;
  // gaussian, a square with many points on its sides (ties for every extreme), a circle, a grid,
  // a thin sliver far from the origin, and duplicates
  for (const int n : {9, 65, 300, 5000}) {
    const size_t m = static_cast<size_t>(n);
    std::vector<Eigen::Vector2d> gauss(m), square(m), circle(m), sliver(m);
    for (int k = 0; k < n; ++k) {
      gauss[size_t(k)] = {g(rng), g(rng)};
      const double t = unit(rng);
      square[size_t(k)] = k % 3 == 0   ? Eigen::Vector2d(unit(rng), unit(rng))
                          : k % 3 == 1 ? Eigen::Vector2d(t, k % 2 ? 1.0 : -1.0)
                                       : Eigen::Vector2d(k % 2 ? 1.0 : -1.0, t);
      circle[size_t(k)] = {std::cos(7.0 * k), std::sin(7.0 * k)};
      sliver[size_t(k)] = {1e3 + 1e-3 * unit(rng), 5.0 + 1e-9 * unit(rng)};
    }
    for (auto* set : {&gauss, &square, &circle, &sliver}) {
      sets.push_back(*set);
    }
  }
  std::vector<Eigen::Vector2d> grid, repeated;
  for (int i = 0; i < 40; ++i) {
    for (int j = 0; j < 40; ++j) {
      grid.emplace_back(0.1 * i, 0.1 * j);
      repeated.emplace_back(double(i % 3), double(j % 2));
    }
  }
  sets.push_back(grid);
  sets.push_back(repeated);
  for (const auto& pts : sets) {
    std::vector<Eigen::Vector2d> kept = pts;
    drop_inner_points(kept);
    EXPECT_LE(kept.size(), pts.size());
    const std::vector<Eigen::Vector2d> filtered = convex_hull_2d(kept), plain = convex_hull_2d(pts);
    ASSERT_EQ(filtered.size(), plain.size()) << pts.size();
    for (size_t k = 0; k < plain.size(); ++k) {
      EXPECT_EQ(filtered[k], plain[k]) << pts.size() << " " << k;
    }
  }
  // (and it does drop: most of the 5,000-point gaussian cloud lies inside its octagon)
  std::vector<Eigen::Vector2d> cloud = sets[12];
  ASSERT_EQ(cloud.size(), 5000u);
  drop_inner_points(cloud);
  EXPECT_LT(cloud.size(), 1000u);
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

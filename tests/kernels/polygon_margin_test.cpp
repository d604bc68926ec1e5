// SPDX-License-Identifier: GPL-3.0-or-later
#include "kernels/polygon_margin.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "kernels/convex_hull_2d.h"

namespace plinth {
namespace {

TEST(ConvexPolygonMargin, InsideOutsideAndDegenerate) {
  const std::vector<Eigen::Vector2d> square = {{0, 0}, {2, 0}, {2, 1}, {0, 1}};
  EXPECT_NEAR(convex_polygon_margin(square, {1.0, 0.5}), 0.5, 1e-12);
  EXPECT_NEAR(convex_polygon_margin(square, {1.8, 0.5}), 0.2, 1e-12);
  EXPECT_NEAR(convex_polygon_margin(square, {3.0, 0.5}), -1.0, 1e-12);
  EXPECT_NEAR(convex_polygon_margin(square, {3.0, 2.0}), -std::sqrt(2.0), 1e-12);  // a corner
  EXPECT_NEAR(convex_polygon_margin(square, {2.0, 0.5}), 0.0, 1e-12);
  // clockwise is outside-in: every point fails the left test
  const std::vector<Eigen::Vector2d> cw = {{0, 0}, {0, 1}, {2, 1}, {2, 0}};
  EXPECT_LT(convex_polygon_margin(cw, {1.0, 0.5}), 0.0);
  // a segment and a point are never positive
  EXPECT_NEAR(convex_polygon_margin({{0, 0}, {1, 0}}, {0.5, 0.0}), 0.0, 1e-12);
  EXPECT_NEAR(convex_polygon_margin({{0, 0}, {1, 0}}, {0.5, 0.3}), -0.3, 1e-12);
  EXPECT_NEAR(convex_polygon_margin({{1, 1}}, {1, 2}), -1.0, 1e-12);
  EXPECT_TRUE(std::isinf(convex_polygon_margin({}, {0, 0})));
}

TEST(ConvexPolygonMargin, OutsideDistanceIsTheNearestOfAllEdges) {
  // outside, only the edges facing q are measured: on random hulls and points, the result is
  // the nearest of every edge's distance, as a brute force over all edges finds it
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int i = 0; i < 300; ++i) {
    std::vector<Eigen::Vector2d> points(size_t(3 + i % 20));
    for (Eigen::Vector2d& p : points) {
      p = Eigen::Vector2d(u(rng), 0.3 * u(rng));
    }
    const std::vector<Eigen::Vector2d> hull = convex_hull_2d(points);
    for (int j = 0; j < 20; ++j) {
      const Eigen::Vector2d q(2 * u(rng), 2 * u(rng));
      double nearest = std::numeric_limits<double>::infinity();
      for (size_t k = 0; k < hull.size(); ++k) {
        const Eigen::Vector2d a = hull[k], b = hull[(k + 1) % hull.size()];
        const double t = std::clamp((q - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
        nearest = std::min(nearest, (a + t * (b - a) - q).norm());
      }
      const double m = convex_polygon_margin(hull, q);
      EXPECT_NEAR(std::abs(m), nearest, 1e-12);
    }
  }
}

TEST(ConvexPolygonMargin, AtLeastAnswersAsTheMarginDoes) {
  // on random hulls (and a segment, a point, nothing), points and thresholds of either sign:
  // the same answer as comparing the margin itself
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> u(-1, 1);
  int yes = 0, no = 0;
  for (int i = 0; i < 300; ++i) {
    std::vector<Eigen::Vector2d> points(size_t(i % 23));
    for (Eigen::Vector2d& p : points) {
      p = Eigen::Vector2d(u(rng), 0.5 * u(rng));
    }
    const std::vector<Eigen::Vector2d> hull = convex_hull_2d(points);
    for (int j = 0; j < 20; ++j) {
      const Eigen::Vector2d q(u(rng), 0.5 * u(rng));
      const double m = 0.3 * u(rng);
      const bool at_least = convex_polygon_margin_at_least(hull, q, m);
      EXPECT_EQ(at_least, convex_polygon_margin(hull, q) >= m);
      (at_least ? yes : no)++;
    }
  }
  EXPECT_GT(yes, 300);
  EXPECT_GT(no, 300);
}

TEST(ConvexPolygonMargin, ANearDuplicateCornerIsACorner) {
  // a hull of cut points can keep two corners a rounding apart (one point cut from two faces);
  // the edge between them has no meaningful direction. Here it points across the square (from
  // (1, 0) towards (0, 1)), so taken as a line it would put (0.8, 0.5) outside
  const double eps = std::ldexp(1.0, -52);
  const std::vector<Eigen::Vector2d> square = {{0, 0}, {1, 0}, {1 - eps, eps}, {1, 1}, {0, 1}};
  EXPECT_NEAR(convex_polygon_margin(square, {0.8, 0.5}), 0.2, 1e-9);
  EXPECT_TRUE(convex_polygon_margin_at_least(square, {0.8, 0.5}, 0.15));
  EXPECT_FALSE(convex_polygon_margin_at_least(square, {0.8, 0.5}, 0.25));
  // outside, beyond the near-duplicate corners: their distance
  EXPECT_NEAR(convex_polygon_margin(square, {1.5, -0.5}), -std::sqrt(0.5), 1e-9);
  // three corners within rounding of one another: a point, never a positive margin
  const std::vector<Eigen::Vector2d> speck = {{1, 1}, {1 + 2 * eps, 1}, {1, 1 + 2 * eps}};
  EXPECT_NEAR(convex_polygon_margin(speck, {1, 1.5}), -0.5, 1e-9);
  EXPECT_FALSE(convex_polygon_margin_at_least(speck, {1, 1}, 1e-12));
}

}  // namespace
}  // namespace plinth

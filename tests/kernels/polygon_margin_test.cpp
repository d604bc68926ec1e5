// SPDX-License-Identifier: GPL-3.0-or-later
#include "kernels/polygon_margin.h"

#include <gtest/gtest.h>

#include <cmath>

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

}  // namespace
}  // namespace plinth

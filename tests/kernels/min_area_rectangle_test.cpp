// SPDX-License-Identifier: GPL-3.0-or-later
#include "kernels/min_area_rectangle.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "kernels/convex_hull_2d.h"

namespace plinth {
namespace {

TEST(MinAreaRectangle, FindsATurnedRectangle) {
  // a 2 x 0.5 rectangle turned by 30 degrees and moved
  const Eigen::Rotation2Dd R(M_PI / 6);
  std::vector<Eigen::Vector2d> corners;
  for (auto [x, y] : {std::pair{-1.0, -0.25}, {1.0, -0.25}, {1.0, 0.25}, {-1.0, 0.25}}) {
    corners.push_back(R * Eigen::Vector2d(x, y) + Eigen::Vector2d(3, -2));
  }
  const Rectangle2d r = min_area_rectangle(convex_hull_2d(corners));
  EXPECT_NEAR(r.size.x() * r.size.y(), 1.0, 1e-12);
  EXPECT_NEAR(std::max(r.size.x(), r.size.y()), 2.0, 1e-12);
  EXPECT_TRUE(r.center.isApprox(Eigen::Vector2d(3, -2), 1e-12));
  // its long side runs along the turned x axis
  const Eigen::Vector2d long_axis =
      r.size.x() > r.size.y() ? r.axis : Eigen::Vector2d(-r.axis.y(), r.axis.x());
  EXPECT_NEAR(std::abs(long_axis.dot(R * Eigen::Vector2d::UnitX())), 1.0, 1e-12);
}

TEST(MinAreaRectangle, IsNoLargerThanTheAxisAlignedBox) {
  // a regular hexagon: the best rectangle beats the axis-aligned one or ties it
  std::vector<Eigen::Vector2d> hex;
  for (int k = 0; k < 6; ++k) {
    hex.emplace_back(std::cos(k * M_PI / 3 + 0.1), std::sin(k * M_PI / 3 + 0.1));
  }
  const std::vector<Eigen::Vector2d> hull = convex_hull_2d(hex);
  Eigen::Vector2d lo = hull[0], hi = hull[0];
  for (const auto& p : hull) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const Rectangle2d r = min_area_rectangle(hull);
  EXPECT_LE(r.size.x() * r.size.y(), (hi - lo).prod() + 1e-12);
  EXPECT_NEAR(r.size.x() * r.size.y(), 2 * std::sqrt(3.0), 1e-9);  // side along an edge: 2 x sqrt 3
}

}  // namespace
}  // namespace plinth

// SPDX-License-Identifier: GPL-3.0-or-later
#include "kernels/settle_support.h"

#include <gtest/gtest.h>

#include <cmath>

namespace plinth {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

// a grid of points over [-0.03, 0.03]² with depth depth(x, y)
template <typename Depth>
std::vector<Eigen::Vector3d> grid(Depth depth) {
  std::vector<Eigen::Vector3d> p;
  for (int i = -6; i <= 6; ++i) {
    for (int j = -6; j <= 6; ++j) {
      const double x = 0.005 * i, y = 0.005 * j;
      p.emplace_back(x, y, depth(x, y));
    }
  }
  return p;
}

TEST(SettleSupport, AFlatBaseIsAllSupportAtNoTilt) {
  const auto p = grid([](double, double) { return 0.0; });
  const SettledSupport s = settle_support(p, {0.001, 0.002}, 2.5e-4, 3 * kDeg);
  EXPECT_EQ(s.points.size(), p.size());
  EXPECT_EQ(s.tilt, 0.0);
  EXPECT_TRUE(s.over);
}

TEST(SettleSupport, ABaseOffItsFittedPlaneRocksOntoIt) {
  // a plane tilted 2 degrees about y: all of it supports once the object has rocked 2 degrees
  const double slope = std::tan(2 * kDeg);
  const auto p = grid([&](double x, double) { return slope * x; });
  const SettledSupport s = settle_support(p, {0.0, 0.0}, 2.5e-4, 3 * kDeg);
  EXPECT_EQ(s.points.size(), p.size());
  EXPECT_NEAR(s.tilt, 2 * kDeg, 1e-9);
}

TEST(SettleSupport, ACurvedPatchTouchesOnItsLowestStripAndRocksWhenTheCoGIsBesideIt) {
  // a cylinder of radius 0.1 along y, deepest along x = 0
  const auto depth = [](double x, double) { return -(0.1 - std::sqrt(0.01 - x * x)); };
  const auto p = grid(depth);
  // CoG line 2 mm beside the lowest strip: it rocks onto the facet between that strip and the
  // next column (26 points), tilted by the cylinder's chord there
  const SettledSupport near = settle_support(p, {0.002, 0.0}, 1e-4, 0.0);
  EXPECT_EQ(near.points.size(), 26u);
  for (int32_t i : near.points) {
    EXPECT_TRUE(p[size_t(i)].x() == 0.0 || std::abs(p[size_t(i)].x() - 0.005) < 1e-12);
  }
  EXPECT_NEAR(near.tilt, std::atan(-depth(0.005, 0) / 0.005), 1e-9);
  // CoG line 1.2 cm aside: the object rolls until the facet under it is down, about the slope
  // of the cylinder between 1 and 1.5 cm (asin(0.0125 / 0.1), 7.2 degrees)
  const SettledSupport aside = settle_support(p, {0.012, 0.0}, 2.5e-4, 0.0);
  EXPECT_NEAR(aside.tilt, std::asin(0.0125 / 0.1), 0.5 * kDeg);
  EXPECT_GT(aside.tilt, 3 * kDeg);
}

TEST(SettleSupport, ARimAHairHighIsCaughtWithinTheRockAngle) {
  // a ring of radius 3 cm at depth 0, its x > 0 half 1 mm shallower (tilted off by about 2 deg
  // at its far side)
  std::vector<Eigen::Vector3d> p;
  for (int k = 0; k < 36; ++k) {
    const double a = k * 10 * kDeg, x = 0.03 * std::cos(a), y = 0.03 * std::sin(a);
    p.emplace_back(x, y, x > 0.001 ? -0.001 * x / 0.03 : 0.0);
  }
  const Eigen::Vector2d g(-0.005, 0.0);
  const SettledSupport rocking = settle_support(p, g, 2.5e-4, 3 * kDeg);
  EXPECT_EQ(rocking.points.size(), p.size());
  const SettledSupport rigid = settle_support(p, g, 2.5e-4, 0.0);
  EXPECT_LT(rigid.points.size(), p.size());
}

TEST(SettleSupport, ACoGLineBeyondThePointsIsNotOver) {
  const auto p = grid([](double x, double) { return 0.05 * x; });
  const SettledSupport s = settle_support(p, {0.2, 0.0}, 1e-4, 3 * kDeg);
  EXPECT_FALSE(s.over);
  ASSERT_FALSE(s.points.empty());
  for (int32_t i : s.points) {
    EXPECT_NEAR(p[size_t(i)].x(), 0.03, 1e-12);  // the deepest column
  }
}

}  // namespace
}  // namespace plinth

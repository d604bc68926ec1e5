// SPDX-License-Identifier: GPL-3.0-or-later
#include "kernels/slab_section.h"

#include <gtest/gtest.h>

#include "kernels/convex_hull_2d.h"

namespace plinth {
namespace {

// the unit cube [0, 1]^3 as 12 triangles, outward
void unit_cube(MatX3d& V, MatX3i& F) {
  V.resize(8, 3);
  V << 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0, 0, 1, 1, 0, 1, 1, 1, 1, 0, 1, 1;
  F.resize(12, 3);
  F << 0, 2, 1, 0, 3, 2, 4, 5, 6, 4, 6, 7, 0, 1, 5, 0, 5, 4, 1, 2, 6, 1, 6, 5, 2, 3, 7, 2, 7, 6, 3,
      0, 4, 3, 4, 7;
}

TEST(SlabSection, ACubeCutThroughItsMiddleOrAtItsTopIsItsSquare) {
  MatX3d V;
  MatX3i F;
  unit_cube(V, F);
  PlaneFrame plane;
  // through the middle: only edge crossings (no vertex within 0.1 of z = 0.5)
  plane.origin = Eigen::Vector3d(0.5, 0.5, 0.5);
  const auto middle = slab_section_points(V, F, plane, 0.1);
  EXPECT_FALSE(middle.empty());
  for (const Eigen::Vector2d& p : middle) {
    EXPECT_LE(p.cwiseAbs().maxCoeff(), 0.5 + 1e-12);
  }
  EXPECT_NEAR(polygon_area(convex_hull_2d(middle)), 1.0, 1e-12);
  // at the top: the top's corners and the crossings 0.1 below
  plane.origin = Eigen::Vector3d(0.5, 0.5, 1.0);
  EXPECT_NEAR(polygon_area(convex_hull_2d(slab_section_points(V, F, plane, 0.1))), 1.0, 1e-12);
  // a tilted plane through a corner: a small triangle about it
  plane.origin = Eigen::Vector3d(1, 1, 1);
  plane.n = Eigen::Vector3d(1, 1, 1).normalized();
  plane.u = Eigen::Vector3d(1, -1, 0).normalized();
  plane.w = plane.n.cross(plane.u);
  const auto corner = convex_hull_2d(slab_section_points(V, F, plane, 0.05));
  EXPECT_GT(polygon_area(corner), 0);
  EXPECT_LT(polygon_area(corner), 0.05);
  // beyond the cube: nothing
  plane.origin = Eigen::Vector3d(0.5, 0.5, 2.0);
  plane.n = Eigen::Vector3d::UnitZ();
  plane.u = Eigen::Vector3d::UnitX();
  plane.w = Eigen::Vector3d::UnitY();
  EXPECT_TRUE(slab_section_points(V, F, plane, 0.1).empty());
}

TEST(SlabSection, ChosenFacesOnlyAreCutAndAppended) {
  MatX3d V;
  MatX3i F;
  unit_cube(V, F);
  PlaneFrame plane;
  plane.origin = Eigen::Vector3d(0.5, 0.5, 0.5);
  // the side at x = 1 (faces 6 and 7) through the middle: points on u = 0.5 only, after what
  // was there
  std::vector<Eigen::Vector2d> out = {Eigen::Vector2d(7, 7)};
  const std::vector<int32_t> side = {6, 7};
  slab_section_points(V, F, side, plane, 0.1, out);
  ASSERT_GT(out.size(), 1u);
  EXPECT_EQ(out.front(), Eigen::Vector2d(7, 7));
  for (size_t k = 1; k < out.size(); ++k) {
    EXPECT_NEAR(out[k].x(), 0.5, 1e-12);
    EXPECT_LE(std::abs(out[k].y()), 0.5 + 1e-12);
  }
  // the top (faces 2 and 3) in a slab about the middle: nothing; about the top: its square
  const std::vector<int32_t> top = {2, 3};
  std::vector<Eigen::Vector2d> none;
  slab_section_points(V, F, top, plane, 0.1, none);
  EXPECT_TRUE(none.empty());
  plane.origin.z() = 1.0;
  std::vector<Eigen::Vector2d> square;
  slab_section_points(V, F, top, plane, 0.1, square);
  EXPECT_NEAR(polygon_area(convex_hull_2d(square)), 1.0, 1e-12);
}

}  // namespace
}  // namespace plinth

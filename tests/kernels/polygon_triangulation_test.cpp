// SPDX-License-Identifier: GPL-3.0-or-later
#include "kernels/polygon_triangulation.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

namespace plinth {
namespace {

// total signed area along +z of triangles
double area_z(const MatX3d& V, const std::vector<std::array<int32_t, 3>>& tris) {
  double a = 0;
  for (const auto& t : tris) {
    const Eigen::Vector3d p = V.row(t[0]), q = V.row(t[1]), r = V.row(t[2]);
    a += 0.5 * (q - p).cross(r - p).z();
  }
  return a;
}

TEST(PolygonTriangulation, ConcaveLKeepsAreaAndWinding) {
  // an L: area 3 (a 2x2 square less a 1x1 corner), counter-clockwise seen from +z
  MatX3d V(6, 3);
  V << 0, 0, 0, 2, 0, 0, 2, 1, 0, 1, 1, 0, 1, 2, 0, 0, 2, 0;
  const std::vector<int32_t> loop = {0, 1, 2, 3, 4, 5};
  std::vector<std::array<int32_t, 3>> tris;
  triangulate_polygon(V, loop, tris);
  ASSERT_EQ(tris.size(), 4u);
  EXPECT_NEAR(area_z(V, tris), 3.0, 1e-12);
  // every triangle is wound like the polygon (no fold over the reflex corner)
  for (const auto& t : tris) {
    EXPECT_GT(area_z(V, {t}), 0.0);
  }
}

TEST(PolygonTriangulation, ClockwiseLoopStaysClockwise) {
  MatX3d V(4, 3);
  V << 0, 0, 0, 0, 1, 0, 1, 1, 0, 1, 0, 0;
  std::vector<std::array<int32_t, 3>> tris;
  triangulate_polygon(V, std::vector<int32_t>{0, 1, 2, 3}, tris);
  ASSERT_EQ(tris.size(), 2u);
  EXPECT_NEAR(area_z(V, tris), -1.0, 1e-12);
}

}  // namespace
}  // namespace plinth

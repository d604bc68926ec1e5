// SPDX-License-Identifier: GPL-3.0-or-later
#include "kernels/grid_triangulation.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <limits>

namespace plinth {
namespace {

// a pinhole camera at the origin looking along +z at depth(x, y) per pixel
MatX3d depth_image(int w, int h, const std::function<double(int, int)>& depth) {
  MatX3d P(w * h, 3);
  for (int r = 0; r < h; ++r) {
    for (int c = 0; c < w; ++c) {
      const double z = depth(c, r);
      P.row(r * w + c) << (c - w / 2) * 0.002 * z, (r - h / 2) * 0.002 * z, z;
    }
  }
  return P;
}

TEST(GridTriangulation, PlaneGivesTwoTrianglesPerCellFacingTheSensor) {
  const MatX3d P = depth_image(8, 6, [](int, int) { return 1.0; });
  const GridTriangulation g = grid_triangulation(P, 8, 6, Eigen::Vector3d::Zero(), {});
  EXPECT_EQ(g.F.rows(), 2 * 7 * 5);
  EXPECT_EQ(g.V.rows(), 48);
  for (int f = 0; f < g.F.rows(); ++f) {
    const Eigen::Vector3d a = g.V.row(g.F(f, 0)), b = g.V.row(g.F(f, 1)), c = g.V.row(g.F(f, 2));
    // the normal points back at the sensor (towards -z)
    EXPECT_LT((b - a).cross(c - a).dot(a), 0.0);
  }
}

TEST(GridTriangulation, NoTriangleCrossesADepthJump) {
  // a box face at 0.7 m in front of a wall at 1.0 m, in the middle columns
  const MatX3d P = depth_image(20, 10, [](int c, int) { return c >= 8 && c < 12 ? 0.7 : 1.0; });
  GridTriangulationOptions o;
  const GridTriangulation g = grid_triangulation(P, 20, 10, Eigen::Vector3d::Zero(), o);
  for (int f = 0; f < g.F.rows(); ++f) {
    double lo = 10, hi = 0;
    for (int k = 0; k < 3; ++k) {
      lo = std::min(lo, g.V(g.F(f, k), 2));
      hi = std::max(hi, g.V(g.F(f, k), 2));
    }
    EXPECT_EQ(lo, hi) << "triangle " << f << " spans the jump";
  }
  // the two jump columns lose their cells: 9 rows x 2 cells x 2 triangles
  EXPECT_EQ(g.dropped_cells, 9 * 2 * 2);
  EXPECT_EQ(g.F.rows(), 2 * 19 * 9 - 36);
}

TEST(GridTriangulation, MissingPointRemovesOnlyItsTriangles) {
  MatX3d P = depth_image(5, 5, [](int, int) { return 1.0; });
  P.row(2 * 5 + 2).setConstant(std::numeric_limits<double>::quiet_NaN());
  const GridTriangulation g = grid_triangulation(P, 5, 5, Eigen::Vector3d::Zero(), {});
  EXPECT_EQ(g.invalid_points, 1);
  // the four cells around the hole keep one triangle each (their other corner triangle)
  EXPECT_EQ(g.F.rows(), 2 * 16 - 4);
  for (int v = 0; v < g.V.rows(); ++v) {
    EXPECT_TRUE(g.V.row(v).allFinite());
    EXPECT_NE(g.source[size_t(v)], 12);
  }
}

TEST(GridTriangulation, LongEdgesAreCut) {
  const MatX3d P = depth_image(4, 4, [](int, int) { return 1.0; });
  GridTriangulationOptions o;
  o.max_edge = 0.001;  // shorter than the 2 mm pixel spacing
  const GridTriangulation g = grid_triangulation(P, 4, 4, Eigen::Vector3d::Zero(), o);
  EXPECT_EQ(g.F.rows(), 0);
  EXPECT_EQ(g.dropped_cells, 2 * 9);
}

}  // namespace
}  // namespace plinth

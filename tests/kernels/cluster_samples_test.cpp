// SPDX-License-Identifier: GPL-3.0-or-later
#include "kernels/cluster_samples.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "tests/kernels/test_meshes.h"

namespace plinth {
namespace {

TEST(ClusterSamples, BoundaryCornersAndGridInsideTheTopOfACube) {
  MatX3d V;
  MatX3i F;
  test::unit_cube(V, F);
  // the top face pair (z = 1) in a frame at its centre, normal up
  PlaneFrame plane;
  plane.origin = Eigen::Vector3d(0.5, 0.5, 1.0);
  const std::vector<int32_t> top = {2, 3};
  const std::vector<SurfaceSample> s = cluster_samples(V, F, top, plane, 0.25, 100, 1e-3);
  // 4 boundary corners (the diagonal is used twice, not a boundary), pulled in by 1 mm
  int corners = 0;
  for (size_t k = 0; k < 4; ++k) {
    EXPECT_NEAR(s[k].uw.cwiseAbs().minCoeff(), 0.5 - 1e-3 / std::sqrt(2.0), 1e-9);
    EXPECT_NEAR(s[k].offset, 0.0, 1e-12);
    ++corners;
  }
  EXPECT_EQ(corners, 4);
  // the grid: nodes at multiples of 0.25 in [-0.5, 0.5]², each once although the diagonal
  // belongs to both triangles
  EXPECT_EQ(s.size(), 4u + 25u);
  for (size_t k = 4; k < s.size(); ++k) {
    EXPECT_LE(s[k].uw.cwiseAbs().maxCoeff(), 0.5 + 1e-12);
  }
}

TEST(ClusterSamples, OffsetsFollowATiltedFaceAndBoundaryIsStrided) {
  // one triangle rising along u: offset = 0.1 u
  MatX3d V(3, 3);
  V << 0, 0, 0, 1, 0, 0.1, 0, 1, 0;
  MatX3i F(1, 3);
  F << 0, 1, 2;
  const std::vector<int32_t> faces = {0};
  const std::vector<SurfaceSample> s = cluster_samples(V, F, faces, PlaneFrame{}, 0.1, 2, 0.0);
  // 3 boundary vertices strided to 2
  ASSERT_GE(s.size(), 2u);
  EXPECT_NEAR(s[0].offset, 0.0, 1e-12);
  for (size_t k = 2; k < s.size(); ++k) {
    EXPECT_NEAR(s[k].offset, 0.1 * s[k].uw.x(), 1e-12);
    EXPECT_LE(s[k].uw.sum(), 1.0 + 1e-12);
  }
  EXPECT_EQ(s.size(), 2u + 66u);  // nodes (i, j) with i + j <= 10
  EXPECT_THROW(cluster_samples(V, F, faces, PlaneFrame{}, 0.0, 2), std::invalid_argument);
}

}  // namespace
}  // namespace plinth

// SPDX-License-Identifier: GPL-3.0-or-later
#include "kernels/plane_fit.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <vector>

namespace plinth {
namespace {

TEST(PlaneFit, TiltedSquareFarFromTheOrigin) {
  // a 2 x 1 rectangle turned 30 degrees about x, moved 1 km away, as 2 triangles
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(M_PI / 6, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const Eigen::Vector3d t(1000, -500, 200);
  MatX3d V(4, 3);
  const Eigen::Vector3d corners[4] = {{0, 0, 0}, {2, 0, 0}, {2, 1, 0}, {0, 1, 0}};
  for (int i = 0; i < 4; ++i) {
    V.row(i) = (R * corners[i] + t).transpose();
  }
  MatX3i F(2, 3);
  F << 0, 1, 2, 0, 2, 3;
  const std::vector<int32_t> faces = {0, 1};
  const PlaneFit p = fit_plane(V, F, faces);
  EXPECT_NEAR(p.area, 2.0, 1e-9);
  EXPECT_TRUE(p.normal.isApprox(R * Eigen::Vector3d::UnitZ(), 1e-9));
  EXPECT_TRUE(p.centroid.isApprox(R * Eigen::Vector3d(1, 0.5, 0) + t, 1e-12));
  // reversed winding turns the normal
  MatX3i G(2, 3);
  G << 0, 2, 1, 0, 3, 2;
  EXPECT_TRUE(fit_plane(V, G, faces).normal.isApprox(-(R * Eigen::Vector3d::UnitZ()), 1e-9));
}

}  // namespace
}  // namespace plinth

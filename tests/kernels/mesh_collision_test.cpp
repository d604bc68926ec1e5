// SPDX-License-Identifier: GPL-3.0-or-later
#include "kernels/mesh_collision.h"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/kernels/test_meshes.h"

namespace plinth {
namespace {

Eigen::Isometry3d shifted(double x, double y, double z) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(x, y, z);
  return X;
}

TEST(MeshCollision, SeparatedTouchingOverlappingAndNested) {
  MatX3d V;
  MatX3i F;
  test::unit_cube(V, F);
  const CollisionMesh cube(V, F);
  EXPECT_EQ(cube.triangles(), 12);
  const Eigen::Isometry3d I = Eigen::Isometry3d::Identity();
  // half a unit apart along x
  EXPECT_FALSE(meshes_collide(cube, I, cube, shifted(1.5, 0, 0)));
  EXPECT_NEAR(mesh_distance(cube, I, cube, shifted(1.5, 0, 0)), 0.5, 1e-9);
  // diagonal gap: the corners' distance
  EXPECT_NEAR(mesh_distance(cube, I, cube, shifted(1.3, 1.4, 0)), 0.5, 1e-9);
  // overlapping
  EXPECT_TRUE(meshes_collide(cube, I, cube, shifted(0.5, 0.2, 0.1)));
  EXPECT_EQ(mesh_distance(cube, I, cube, shifted(0.5, 0.2, 0.1)), 0.0);
  // turned 45 degrees about z and pushed into the other: collides
  Eigen::Isometry3d X = shifted(1.3, 0.3, 0);
  X.linear() = Eigen::AngleAxisd(M_PI / 4, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  EXPECT_TRUE(meshes_collide(cube, I, cube, X));
  // a small cube wholly inside: surfaces do not meet (the parity test's job)
  MatX3d Vs = V * 0.2;
  const CollisionMesh small(Vs, F);
  EXPECT_FALSE(meshes_collide(cube, I, small, shifted(0.4, 0.4, 0.4)));
}

TEST(MeshCollision, AFaceSubsetLeavesTheOthersOut) {
  MatX3d V;
  MatX3i F;
  test::unit_cube(V, F);
  // the top face pair only (faces 2, 3 at z = 1)
  const std::vector<int32_t> top = {2, 3};
  const CollisionMesh lid(V, F, top);
  EXPECT_EQ(lid.triangles(), 2);
  const CollisionMesh cube(V, F);
  // a cube just below the lid's plane, over it: 0.25 below
  EXPECT_NEAR(mesh_distance(lid, Eigen::Isometry3d::Identity(), cube, shifted(0, 0, -0.25 - 1)),
              1.25, 1e-9);
  // an empty subset is never in collision and infinitely far
  const CollisionMesh none(V, F, std::span<const int32_t>{});
  EXPECT_FALSE(
      meshes_collide(none, Eigen::Isometry3d::Identity(), cube, Eigen::Isometry3d::Identity()));
  EXPECT_TRUE(std::isinf(
      mesh_distance(none, Eigen::Isometry3d::Identity(), cube, Eigen::Isometry3d::Identity())));
}

}  // namespace
}  // namespace plinth

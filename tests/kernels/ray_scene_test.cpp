// SPDX-License-Identifier: GPL-3.0-or-later
#include "kernels/ray_scene.h"

#include <gtest/gtest.h>

#include "tests/kernels/test_meshes.h"

namespace plinth {
namespace {

TEST(RayScene, HitsTheRightFaceAtTheRightDistanceWithItsWindingNormal) {
  MatX3d V;
  MatX3i F;
  test::unit_cube(V, F);
  const RayScene scene(V, F);
  // straight down onto the top (faces 2, 3 wind up, +z)
  const RayScene::Hit top = scene.intersect({0.25, 0.75, 3.0}, {0, 0, -1});
  ASSERT_GE(top.face, 2);
  ASSERT_LE(top.face, 3);
  EXPECT_NEAR(top.t, 2.0, 1e-6);
  EXPECT_NEAR(top.n.z(), 1.0, 1e-6);
  // from inside, up: the same faces, the normal still as the face winds
  const RayScene::Hit inside = scene.intersect({0.5, 0.5, 0.5}, {0, 0, 1});
  EXPECT_NEAR(inside.t, 0.5, 1e-6);
  EXPECT_NEAR(inside.n.z(), 1.0, 1e-6);
  // sideways into x = 1 (faces 8, 9 wind +x)
  const RayScene::Hit side = scene.intersect({-1, 0.3, 0.6}, {2, 0, 0});
  EXPECT_NEAR(side.t, 0.5, 1e-6);       // in units of |dir| = 2
  EXPECT_NEAR(side.n.x(), -1.0, 1e-6);  // the x = 0 face winds -x
}

TEST(RayScene, MissesAndRangeLimits) {
  MatX3d V;
  MatX3i F;
  test::unit_cube(V, F);
  const RayScene scene(V, F);
  EXPECT_EQ(scene.intersect({2, 2, 2}, {1, 0, 0}).face, -1);
  EXPECT_EQ(scene.intersect({0.5, 0.5, 3.0}, {0, 0, -1}, 1.5).face, -1);  // stops short
  EXPECT_GE(scene.intersect({0.5, 0.5, 3.0}, {0, 0, -1}, 2.5).face, 0);
}

}  // namespace
}  // namespace plinth

// SPDX-License-Identifier: GPL-3.0-or-later
#include "kernels/ray_scene.h"

#include <gtest/gtest.h>

#include <random>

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

TEST(RayScene, BatchesOf16GiveTheSameHitsAsSingleRays) {
  MatX3d V;
  MatX3i F;
  test::unit_cube(V, F);
  const RayScene scene(V, F);
  // 37 random rays from a shell around the cube towards random interior points: three packets,
  // the last one partly empty
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 2.0), in(0.1, 0.9);
  std::vector<RayScene::Ray> rays;
  for (int k = 0; k < 37; ++k) {
    const Eigen::Vector3d o(u(rng), u(rng), 3.0 + u(rng));
    const Eigen::Vector3d d = Eigen::Vector3d(in(rng), in(rng), in(rng)) - o;
    rays.push_back({o.cast<float>(), d.cast<float>(), k % 5 == 0 ? 0.2f : 10.0f});
  }
  std::vector<RayScene::BatchHit> hits(rays.size());
  scene.intersect(rays, hits);
  int hit_count = 0;
  for (size_t k = 0; k < rays.size(); ++k) {
    const RayScene::Hit one =
        scene.intersect(rays[k].origin.cast<double>(), rays[k].dir.cast<double>(), rays[k].t_max);
    EXPECT_EQ(hits[k].face, one.face) << k;
    if (one.face >= 0) {
      ++hit_count;
      EXPECT_NEAR(hits[k].t, one.t, 1e-5) << k;
    }
  }
  EXPECT_GT(hit_count, 20);  // the long rays all end inside the cube
  EXPECT_THROW(scene.intersect(rays, std::span(hits).first(3)), std::invalid_argument);
}

TEST(RayScene, AllHitsCountsEveryCrossingOnce) {
  MatX3d V;
  MatX3i F;
  test::unit_cube(V, F);
  const RayScene scene(V, F);
  std::vector<int32_t> faces;
  // through the cube: in at z = 1, out at z = 0
  scene.all_hits({0.3, 0.6, 2.0}, {0.01, 0.02, -1.0}, 10.0, 16, faces);
  ASSERT_EQ(faces.size(), 2u);
  EXPECT_TRUE(faces[0] == 2 || faces[0] == 3);
  // from inside: one crossing (the parity test's odd count)
  scene.all_hits({0.5, 0.4, 0.3}, {0.3, 0.2, 1.0}, 10.0, 16, faces);
  EXPECT_EQ(faces.size(), 1u);
  // the cap on the count, and the range
  scene.all_hits({0.3, 0.6, 2.0}, {0.01, 0.02, -1.0}, 10.0, 1, faces);
  EXPECT_EQ(faces.size(), 1u);
  scene.all_hits({0.3, 0.6, 2.0}, {0.01, 0.02, -1.0}, 1.5, 16, faces);
  EXPECT_EQ(faces.size(), 1u);
}

TEST(RayScene, ClosestPointFindsTheNearestFaceWithinTheRadius) {
  MatX3d V;
  MatX3i F;
  test::unit_cube(V, F);
  const RayScene scene(V, F);
  // above the top face: straight down onto it
  RayScene::Closest c = scene.closest_point({0.25, 0.75, 1.4}, 1.0);
  ASSERT_GE(c.face, 2);
  ASSERT_LE(c.face, 3);
  EXPECT_NEAR(c.distance, 0.4, 1e-6);
  EXPECT_TRUE(c.p.isApprox(Eigen::Vector3d(0.25, 0.75, 1.0), 1e-6));
  // off a corner: the corner itself
  c = scene.closest_point({1.3, 1.4, 1.0 + 1.2}, 5.0);
  EXPECT_TRUE(c.p.isApprox(Eigen::Vector3d(1, 1, 1), 1e-6));
  EXPECT_NEAR(c.distance, std::sqrt(0.09 + 0.16 + 1.44), 1e-6);
  // inside: the nearest side
  c = scene.closest_point({0.5, 0.9, 0.5}, 1.0);
  EXPECT_NEAR(c.distance, 0.1, 1e-6);
  EXPECT_NEAR(c.p.y(), 1.0, 1e-6);
  // nothing within the radius
  EXPECT_EQ(scene.closest_point({0.5, 0.5, 3.0}, 1.0).face, -1);
}

TEST(ClosestPointOnTriangle, EachVoronoiRegion) {
  const Eigen::Vector3d a(0, 0, 0), b(1, 0, 0), c(0, 1, 0);
  EXPECT_TRUE(closest_point_on_triangle({-1, -1, 1}, a, b, c).isApprox(a));
  EXPECT_TRUE(closest_point_on_triangle({2, -0.5, 0}, a, b, c).isApprox(b));
  EXPECT_TRUE(closest_point_on_triangle({-0.1, 3, 0}, a, b, c).isApprox(c));
  EXPECT_TRUE(
      closest_point_on_triangle({0.5, -2, 0}, a, b, c).isApprox(Eigen::Vector3d(0.5, 0, 0)));
  EXPECT_TRUE(
      closest_point_on_triangle({-2, 0.5, 0}, a, b, c).isApprox(Eigen::Vector3d(0, 0.5, 0)));
  EXPECT_TRUE(closest_point_on_triangle({1, 1, 0}, a, b, c).isApprox(Eigen::Vector3d(0.5, 0.5, 0)));
  EXPECT_TRUE(
      closest_point_on_triangle({0.2, 0.3, 5}, a, b, c).isApprox(Eigen::Vector3d(0.2, 0.3, 0)));
}

}  // namespace
}  // namespace plinth

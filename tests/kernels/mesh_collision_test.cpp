// SPDX-License-Identifier: GPL-3.0-or-later
#include "kernels/mesh_collision.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "kernels/convex_hull_3d.h"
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

// the distance between two disjoint axis-aligned boxes
double box_distance(const Eigen::Vector3d& lo_a, const Eigen::Vector3d& hi_a,
                    const Eigen::Vector3d& lo_b, const Eigen::Vector3d& hi_b) {
  const Eigen::Vector3d gap = (lo_b - hi_a).cwiseMax(lo_a - hi_b).cwiseMax(Eigen::Vector3d::Zero());
  return gap.norm();
}

TEST(MeshCollision, DistanceThroughTheHullKeepsTheTolerance) {
  // the object: two unit cubes 2 apart, one mesh (its hull spans the gap between them)
  MatX3d Vc;
  MatX3i Fc;
  test::unit_cube(Vc, Fc);
  MatX3d V(16, 3);
  V << Vc, Vc.rowwise() + Eigen::RowVector3d(3, 0, 0);
  MatX3i F(24, 3);
  F << Fc, Fc.array() + 8;
  const CollisionMesh object(V, F);
  const CollisionMesh hull(V, convex_hull_3d(V), CollisionMesh::ConvexHull{});
  ASSERT_GT(hull.triangles(), 0);
  // the other: a cube of side 0.5
  const MatX3d Vs = Vc * 0.5;
  const CollisionMesh small(Vs, Fc);

  // the whole scene turned and moved (the distance must not change), the small cube at random
  // places clear of both cubes: in the gap (inside the hull, where its bound is loose), beside,
  // above; the answer is never below the true distance and within 2% or 0.5 mm above it
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  X_WO.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  X_WO.translation() = Eigen::Vector3d(0.3, -2, 5);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> ux(-2, 6), uyz(-2, 3);
  int in_gap = 0, tried = 0;
  while (tried < 300) {
    const Eigen::Vector3d t(ux(rng), uyz(rng), uyz(rng));
    const Eigen::Vector3d lo = t, hi = t + Eigen::Vector3d::Constant(0.5);
    const double d =
        std::min(box_distance(Eigen::Vector3d::Zero(), Eigen::Vector3d::Ones(), lo, hi),
                 box_distance(Eigen::Vector3d(3, 0, 0), Eigen::Vector3d(4, 1, 1), lo, hi));
    if (d < 1e-3) {
      continue;  // touching or overlapping: not a clearance
    }
    ++tried;
    in_gap += (lo.x() > 1 && hi.x() < 3) ? 1 : 0;
    Eigen::Isometry3d X_WS = X_WO;
    X_WS.translate(t);
    const double got = mesh_distance_via_hull(object, hull, X_WO, small, X_WS);
    EXPECT_GE(got, d - 1e-9) << "at " << t.transpose();
    EXPECT_LE(got, 1.02 * d + 5e-4) << "at " << t.transpose();
  }
  EXPECT_GT(in_gap, 0);

  // two pieces: one off the hull's corner (4, 1, 1), where the hull's distance (0.17) is a
  // corner's and so looks final, and one in the gap, inside the hull, 0.4 from the hull's faces
  // but 0.1 from the first cube: the answer is the hidden piece's
  MatX3d Vp(16, 3);
  Vp << (Vc * 0.2).rowwise() + Eigen::RowVector3d(4.1, 1.1, 1.1),
      (Vc * 0.2).rowwise() + Eigen::RowVector3d(1.1, 0.4, 0.4);
  const CollisionMesh pieces(Vp, F);
  EXPECT_NEAR(mesh_distance_via_hull(object, hull, X_WO, pieces, X_WO), 0.1, 5e-4);
  // without the hidden piece: the corner's distance, through the hull alone
  const std::vector<int32_t> first = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11};
  const CollisionMesh corner(Vp, F, first);
  EXPECT_NEAR(mesh_distance_via_hull(object, hull, X_WO, corner, X_WO), std::sqrt(3 * 0.01), 5e-4);

  // no hull triangles (a flat object): the plain query; no object: infinitely far
  const CollisionMesh none(V, F, std::span<const int32_t>{});
  EXPECT_NEAR(
      mesh_distance_via_hull(object, none, Eigen::Isometry3d::Identity(), small, shifted(5, 0, 0)),
      1.0, 5e-4);
  EXPECT_TRUE(std::isinf(
      mesh_distance_via_hull(none, hull, Eigen::Isometry3d::Identity(), small, shifted(5, 0, 0))));
}

TEST(MeshCollision, CollisionThroughTheHullAnswersAsTheFullTest) {
  // the object: two unit cubes 2 apart and 100 small upright triangles in the gap between them
  // (so that its hull, the 4 x 1 x 1 box in 22 triangles, is under a quarter of its own), one
  // mesh, and its hull; the other: a cube of side 0.5
  MatX3d Vc;
  MatX3i Fc;
  test::unit_cube(Vc, Fc);
  constexpr int kFins = 100;
  MatX3d V(16 + 3 * kFins, 3);
  MatX3i F(24 + kFins, 3);
  V.topRows(16) << Vc, Vc.rowwise() + Eigen::RowVector3d(3, 0, 0);
  F.topRows(24) << Fc, Fc.array() + 8;
  for (int k = 0; k < kFins; ++k) {
    const double x = 2.0 + 0.005 * k;
    V.row(16 + 3 * k) = Eigen::RowVector3d(x, 0.45, 0.45);
    V.row(17 + 3 * k) = Eigen::RowVector3d(x, 0.55, 0.45);
    V.row(18 + 3 * k) = Eigen::RowVector3d(x, 0.5, 0.55);
    F.row(24 + k) = Eigen::RowVector3i(16 + 3 * k, 17 + 3 * k, 18 + 3 * k);
  }
  const CollisionMesh object(V, F);
  const CollisionMesh hull(V, convex_hull_3d(V), CollisionMesh::ConvexHull{});
  const MatX3d Vs = Vc * 0.5;
  const CollisionMesh small(Vs, Fc);
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  X_WO.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  X_WO.translation() = Eigen::Vector3d(0.3, -2, 5);

  // the small cube across the first cube's inner face, wholly inside the hull: it meets no
  // hull triangle, yet meets the object (the hull's solid must be asked too)
  Eigen::Isometry3d X_WS = X_WO;
  X_WS.translate(Eigen::Vector3d(0.8, 0.25, 0.25));
  EXPECT_TRUE(meshes_collide(object, X_WO, small, X_WS));
  EXPECT_TRUE(meshes_collide_via_hull(object, hull, X_WO, small, X_WS));
  // in the gap, clear of both cubes and of the fins: no collision either way
  X_WS = X_WO;
  X_WS.translate(Eigen::Vector3d(1.2, 0.25, 0.25));
  EXPECT_FALSE(meshes_collide_via_hull(object, hull, X_WO, small, X_WS));
  ASSERT_LE(4 * hull.triangles(), object.triangles());  // (so the hull is asked)

  // at random places in and around the hull: the same answer as the full test
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> ux(-1, 5), uyz(-1, 2);
  int hits = 0, misses = 0;
  for (int i = 0; i < 400; ++i) {
    X_WS = X_WO;
    X_WS.translate(Eigen::Vector3d(ux(rng), uyz(rng), uyz(rng)));
    const bool full = meshes_collide(object, X_WO, small, X_WS);
    EXPECT_EQ(meshes_collide_via_hull(object, hull, X_WO, small, X_WS), full) << i;
    (full ? hits : misses)++;
  }
  EXPECT_GT(hits, 40);
  EXPECT_GT(misses, 40);
  // no hull triangles: the plain test; no object: nothing collides
  const CollisionMesh none(V, F, std::span<const int32_t>{});
  EXPECT_TRUE(meshes_collide_via_hull(object, none, X_WO, small, X_WO));
  EXPECT_FALSE(meshes_collide_via_hull(none, hull, X_WO, small, X_WO));
}

}  // namespace
}  // namespace plinth

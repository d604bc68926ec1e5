// SPDX-License-Identifier: GPL-3.0-or-later
#include "kernels/orient_faces.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "kernels/mesh_integrals.h"
#include "tests/kernels/test_meshes.h"

namespace plinth {
namespace {

void flip(MatX3i& F, int f) { std::swap(F(f, 1), F(f, 2)); }

TEST(OrientFaces, RepairsScatteredFlipsOnACube) {
  MatX3d V;
  MatX3i F;
  test::unit_cube(V, F);
  const MatX3i good = F;
  for (int f : {1, 4, 9}) {
    flip(F, f);
  }
  const OrientResult r = orient_faces(V, F, face_adjacency(F, V.rows()));
  EXPECT_EQ(r.flipped, 3);
  EXPECT_EQ(r.conflicts, 0);
  EXPECT_EQ(r.num_components, 1);
  EXPECT_TRUE(r.component_closed[0]);
  EXPECT_EQ(F, good);
}

TEST(OrientFaces, TurnsAnInsideOutCubeOutward) {
  MatX3d V;
  MatX3i F;
  test::unit_cube(V, F);
  for (int f = 0; f < 12; ++f) {
    flip(F, f);
  }
  const OrientResult r = orient_faces(V, F, face_adjacency(F, V.rows()));
  EXPECT_EQ(r.flipped, 12);
  EXPECT_NEAR(mesh_integrals(V, F).signed_volume, 1.0, 1e-12);
}

TEST(OrientFaces, ACavityKeepsItsInwardWindingAnInvertedOuterShellIsTurned) {
  // a unit cube around an inward-wound cube of half the size: a hollow solid
  MatX3d Vo, Vi;
  MatX3i Fo, Fi;
  test::unit_cube(Vo, Fo);
  test::unit_cube(Vi, Fi);
  Vi = (Vi.array() * 0.5 + 0.25).matrix();
  for (int f = 0; f < 12; ++f) {
    flip(Fi, f);
  }
  MatX3d V(16, 3);
  V << Vo, Vi;
  MatX3i F(24, 3);
  F << Fo, (Fi.array() + 8).matrix();
  MatX3i G = F;
  OrientResult r = orient_faces(V, G, face_adjacency(G, V.rows()));
  EXPECT_EQ(r.flipped, 0);
  EXPECT_NEAR(mesh_integrals(V, G).signed_volume, 1.0 - 0.125, 1e-12);
  // the whole file inside out: the outer shell is turned, the cavity (now outward) is kept
  for (int f = 0; f < 24; ++f) {
    flip(F, f);
  }
  r = orient_faces(V, F, face_adjacency(F, V.rows()));
  EXPECT_EQ(r.flipped, 12);
  EXPECT_NEAR(mesh_integrals(V, F).signed_volume, 1.0 + 0.125, 1e-12);
}

TEST(OrientFaces, OpenSheetKeepsItsMajorityWinding) {
  // a strip of four triangles, the third flipped
  MatX3d V(6, 3);
  V << 0, 0, 0, 1, 0, 0, 2, 0, 0, 0, 1, 0, 1, 1, 0, 2, 1, 0;
  MatX3i F(4, 3);
  F << 0, 1, 4, 0, 4, 3, 1, 2, 5, 1, 5, 4;
  flip(F, 2);
  const OrientResult r = orient_faces(V, F, face_adjacency(F, V.rows()));
  EXPECT_EQ(r.flipped, 1);
  EXPECT_FALSE(r.component_closed[0]);
  // all normals now +z
  for (int f = 0; f < 4; ++f) {
    const Eigen::Vector3d a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
    EXPECT_GT((b - a).cross(c - a).z(), 0) << "face " << f;
  }
}

TEST(OrientFaces, MoebiusStripReportsAConflict) {
  // a twisted band of 10 quads: no consistent orientation exists
  const int n = 10;
  MatX3d V(2 * n, 3);
  for (int i = 0; i < n; ++i) {
    const double t = 2 * std::numbers::pi * i / n;
    for (int s = 0; s < 2; ++s) {
      const double w = s ? 0.3 : -0.3;
      V.row(2 * i + s) << (1 + w * std::cos(t / 2)) * std::cos(t),
          (1 + w * std::cos(t / 2)) * std::sin(t), w * std::sin(t / 2);
    }
  }
  MatX3i F(2 * n, 3);
  for (int i = 0; i < n; ++i) {
    int a = 2 * i, b = 2 * i + 1, c = 2 * ((i + 1) % n), d = c + 1;
    if (i == n - 1) {
      std::swap(c, d);  // the half twist joins the last quad to the first upside down
    }
    F.row(2 * i) << a, c, d;
    F.row(2 * i + 1) << a, d, b;
  }
  const OrientResult r = orient_faces(V, F, face_adjacency(F, V.rows()));
  EXPECT_GE(r.conflicts, 1);
  EXPECT_FALSE(r.component_closed[0]);
}

TEST(OrientFaces, SeparatesComponents) {
  MatX3d V1, V;
  MatX3i F1, F;
  test::unit_cube(V1, F1);
  V.resize(16, 3);
  V << V1, (V1.array() + 3.0).matrix();
  F.resize(24, 3);
  F << F1, (F1.array() + 8).matrix();
  flip(F, 20);
  const OrientResult r = orient_faces(V, F, face_adjacency(F, V.rows()));
  EXPECT_EQ(r.num_components, 2);
  EXPECT_EQ(r.flipped, 1);
  EXPECT_EQ(r.component[0], 0);
  EXPECT_EQ(r.component[23], 1);
}

}  // namespace
}  // namespace plinth

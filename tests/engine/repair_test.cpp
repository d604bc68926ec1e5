// SPDX-License-Identifier: GPL-3.0-or-later
#include "engine/repair.h"

#include <gtest/gtest.h>

#include "tests/kernels/test_meshes.h"

namespace plinth {
namespace {

// a mesh with one part and provenance 0..F-1
Mesh make_mesh(const MatX3d& V, const MatX3i& F) {
  Mesh m;
  m.V = V;
  m.F = F;
  m.face_part.assign(size_t(F.rows()), 0);
  for (int f = 0; f < F.rows(); ++f) {
    m.face_source.push_back(f);
  }
  m.part_names = {"test"};
  return m;
}

// a triangle soup: every face with its own three vertices
Mesh soup_of(const MatX3d& V, const MatX3i& F) {
  MatX3d S(3 * F.rows(), 3);
  MatX3i G(F.rows(), 3);
  for (int f = 0; f < F.rows(); ++f) {
    for (int k = 0; k < 3; ++k) {
      S.row(3 * f + k) = V.row(F(f, k));
      G(f, k) = 3 * f + k;
    }
  }
  return make_mesh(S, G);
}

TEST(Repair, SoupOfACubeWeldsClosed) {
  MatX3d V;
  MatX3i F;
  test::unit_cube(V, F);
  Mesh m = soup_of(V, F);
  RepairReport r;
  const RepairedTopology t = repair_mesh(m, 1e-9, r);
  EXPECT_EQ(m.V.rows(), 8);
  EXPECT_EQ(r.welded_vertices, 36 - 8);
  EXPECT_EQ(t.orientation.num_components, 1);
  EXPECT_TRUE(t.orientation.component_closed[0]);
}

TEST(Repair, CrackWithinToleranceIsClosedButFartherIsNot) {
  // the cube's top face soup-split and its vertices moved up by 1e-5
  MatX3d V;
  MatX3i F;
  test::unit_cube(V, F);
  Mesh m = soup_of(V, F);
  for (int f = 2; f < 4; ++f) {
    for (int k = 0; k < 3; ++k) {
      m.V(3 * f + k, 2) += 1e-5;
    }
  }
  Mesh far = m;
  RepairReport r;
  EXPECT_TRUE(repair_mesh(m, 1e-4, r).orientation.component_closed[0]);
  RepairReport r2;
  EXPECT_FALSE(repair_mesh(far, 1e-6, r2).orientation.component_closed[0]);
}

TEST(Repair, ManifoldInteriorIsNeverWelded) {
  // a closed cube with an extra vertex 1e-7 from a corner, used by a split of one face:
  // welding it would pinch the surface; it is interior, so it stays
  MatX3d V(9, 3);
  MatX3d C;
  MatX3i F;
  test::unit_cube(C, F);
  V << C, 0.5, 0.5, 1e-7;  // a point just above the middle of the bottom face
  MatX3i G(14, 3);
  // the bottom face (0,2,1),(0,3,2) replaced by a fan around vertex 8
  G << 0, 8, 1, 1, 8, 2, 2, 8, 3, 3, 8, 0, F.bottomRows(10);
  Mesh m = make_mesh(V, G);
  RepairReport r;
  const RepairedTopology t = repair_mesh(m, 0.01, r);
  EXPECT_EQ(r.welded_vertices, 0);
  EXPECT_EQ(m.V.rows(), 9);
  EXPECT_TRUE(t.orientation.component_closed[0]);
}

TEST(Repair, DuplicatesAndDegeneratesAreDroppedAndCounted) {
  MatX3d V;
  MatX3i F;
  test::unit_cube(V, F);
  MatX3i G(15, 3);
  G << F, F.row(3), 0, 0, 5, 4, 4, 6;  // a repeat, two faces repeating a vertex
  Mesh m = make_mesh(V, G);
  RepairReport r;
  const RepairedTopology t = repair_mesh(m, 0, r);
  EXPECT_EQ(r.duplicate_faces, 1);
  EXPECT_EQ(r.degenerate_faces, 2);
  EXPECT_EQ(m.F.rows(), 12);
  EXPECT_TRUE(t.orientation.component_closed[0]);
  // provenance follows the surviving faces
  EXPECT_EQ(m.face_source.back(), 11);
}

TEST(Repair, NeedleCollapseLeavesNoFold) {
  // a closed cube whose top face has a zero-length edge: vertex 8 sits on vertex 6 and joins
  // it with a needle triangle on each side; welding them must leave the cube closed
  MatX3d C;
  MatX3i F;
  test::unit_cube(C, F);
  MatX3d V(9, 3);
  V << C, C.row(6);
  MatX3i G(14, 3);
  // top (4,5,6),(4,6,7) become (4,5,8),(5,6,8) + (4,8,7),(8,6,7): 6 and 8 joined by an edge
  G << F.topRows(2), 4, 5, 8, 5, 6, 8, 4, 8, 7, 8, 6, 7, F.bottomRows(8);
  Mesh m = make_mesh(V, G);
  RepairReport r;
  const RepairedTopology t = repair_mesh(m, 0, r);
  EXPECT_TRUE(t.orientation.component_closed[0]);
  EXPECT_EQ(m.V.rows(), 9);  // interior: not welded
  EXPECT_EQ(r.zero_area_faces, 2);
}

TEST(Repair, FoldMadeByWeldingIsRemovedWhole) {
  // two opposite triangles on distinct but coincident border vertices, on a sheet
  MatX3d V(6, 3);
  V << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 1, 0;
  MatX3i F(2, 3);
  F << 0, 1, 2, 3, 5, 4;
  Mesh m = make_mesh(V, F);
  RepairReport r;
  repair_mesh(m, 0, r);
  EXPECT_EQ(r.folded_faces, 2);
  EXPECT_EQ(m.F.rows(), 0);
}

}  // namespace
}  // namespace plinth

// SPDX-License-Identifier: GPL-3.0-or-later
#include "kernels/face_components.h"

#include <gtest/gtest.h>

#include "tests/kernels/test_meshes.h"

namespace plinth {
namespace {

TEST(FaceComponents, TwoCubesAreTwoComponents) {
  MatX3d V1, V(16, 3);
  MatX3i F1, F(24, 3);
  test::unit_cube(V1, F1);
  V << V1, (V1.array() + 5.0).matrix();
  F << F1, (F1.array() + 8).matrix();
  const FaceComponents c = face_components(face_adjacency(F, V.rows()), F.rows());
  EXPECT_EQ(c.count, 2);
  EXPECT_EQ(c.component[0], 0);
  EXPECT_EQ(c.component[11], 0);
  EXPECT_EQ(c.component[12], 1);
}

TEST(FaceComponents, FinJoinsUnlessManifoldOnly) {
  // three triangles on the edge (0, 1): one component, or three across manifold edges only
  MatX3d V = MatX3d::Zero(5, 3);
  MatX3i F(3, 3);
  F << 0, 1, 2, 1, 0, 3, 0, 1, 4;
  const FaceAdjacency adj = face_adjacency(F, V.rows());
  EXPECT_EQ(face_components(adj, F.rows()).count, 1);
  EXPECT_EQ(face_components(adj, F.rows(), /*manifold_only=*/true).count, 3);
}

}  // namespace
}  // namespace plinth

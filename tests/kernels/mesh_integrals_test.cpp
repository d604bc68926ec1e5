// SPDX-License-Identifier: GPL-3.0-or-later
#include "kernels/mesh_integrals.h"

#include <gtest/gtest.h>

#include "tests/kernels/test_meshes.h"

namespace plinth {
namespace {

TEST(MeshIntegrals, UnitCube) {
  MatX3d V;
  MatX3i F;
  test::unit_cube(V, F);
  const MeshIntegrals m = mesh_integrals(V, F);
  EXPECT_NEAR(m.area, 6.0, 1e-12);
  EXPECT_NEAR(m.signed_volume, 1.0, 1e-12);
  EXPECT_TRUE(m.volume_centroid.isApprox(Eigen::Vector3d(0.5, 0.5, 0.5), 1e-12));
  EXPECT_TRUE(m.surface_centroid.isApprox(Eigen::Vector3d(0.5, 0.5, 0.5), 1e-12));
}

TEST(MeshIntegrals, StaysAccurateFarFromTheOrigin) {
  // a 1 cm cube a kilometre away: the reference point keeps the volume exact to 1e-9
  MatX3d V;
  MatX3i F;
  test::unit_cube(V, F);
  V = (V * 0.01).eval();
  V.rowwise() += Eigen::RowVector3d(1000.0, -2000.0, 500.0);
  const MeshIntegrals m = mesh_integrals(V, F);
  EXPECT_NEAR(m.signed_volume, 1e-6, 1e-15);
  EXPECT_NEAR(m.volume_centroid.x(), 1000.005, 1e-9);
}

TEST(MeshIntegrals, VolumeCentroidDiffersFromSurfaceCentroid) {
  // a unit square pyramid of height 1: volume 1/3, volume centroid at z = 1/4
  MatX3d V(5, 3);
  V << -0.5, -0.5, 0, 0.5, -0.5, 0, 0.5, 0.5, 0, -0.5, 0.5, 0, 0, 0, 1;
  MatX3i F(6, 3);
  F << 0, 2, 1, 0, 3, 2, 0, 1, 4, 1, 2, 4, 2, 3, 4, 3, 0, 4;
  const MeshIntegrals m = mesh_integrals(V, F);
  EXPECT_NEAR(m.signed_volume, 1.0 / 3.0, 1e-12);
  EXPECT_NEAR(m.volume_centroid.z(), 0.25, 1e-12);
  // each slanted face: base 1, slant height sqrt(1.25)
  EXPECT_NEAR(m.area, 1.0 + 4 * 0.5 * std::sqrt(1.25), 1e-12);
  // the base (area 1, at z = 0) pulls the surface centroid below the sides' z = 1/3
  const double sides = 4 * 0.5 * std::sqrt(1.25);
  EXPECT_NEAR(m.surface_centroid.z(), sides / 3.0 / (1.0 + sides), 1e-12);
}

}  // namespace
}  // namespace plinth

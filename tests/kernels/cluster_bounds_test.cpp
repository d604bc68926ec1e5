// SPDX-License-Identifier: GPL-3.0-or-later
#include "kernels/cluster_bounds.h"

#include <gtest/gtest.h>

#include <numbers>

#include "tests/kernels/test_meshes.h"

namespace plinth {
namespace {

TEST(ClusterBounds, CubeFacesAreFlatAndTheWholeCubeIsNot) {
  MatX3d V;
  MatX3i F;
  test::unit_cube(V, F);
  // each face its own cluster (the test cube lists its faces in pairs)
  std::vector<int32_t> per_face(12);
  for (int f = 0; f < 12; ++f) {
    per_face[size_t(f)] = f / 2;
  }
  const ClusterBounds flat = measure_cluster_bounds(V, F, per_face);
  EXPECT_EQ(flat.clusters, 6);
  EXPECT_NEAR(flat.max_slab, 0.0, 1e-12);
  EXPECT_NEAR(flat.max_angle, 0.0, 1e-9);
  // one cluster for everything: a unit slab and faces at least 90 degrees off
  const ClusterBounds whole = measure_cluster_bounds(V, F, std::vector<int32_t>(12, 0));
  EXPECT_NEAR(whole.max_slab, 1.0, 1e-9);
  EXPECT_GE(whole.max_angle, std::numbers::pi / 2 - 1e-9);
}

}  // namespace
}  // namespace plinth

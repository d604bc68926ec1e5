// SPDX-License-Identifier: GPL-3.0-or-later
#include "kernels/convex_hull_3d.h"

#include <gtest/gtest.h>

#include <random>
#include <set>

#include "kernels/mesh_integrals.h"

namespace plinth {
namespace {

TEST(ConvexHull3d, ACubeWithInnerAndFacePointsHasSixSquareFacets) {
  // the 8 corners, the 6 face centres (coplanar with the faces) and 20 points inside
  std::vector<Eigen::Vector3d> pts;
  for (int k = 0; k < 8; ++k) {
    pts.emplace_back(k & 1, (k >> 1) & 1, (k >> 2) & 1);
  }
  for (int a = 0; a < 3; ++a) {
    for (double s : {0.0, 1.0}) {
      Eigen::Vector3d c = Eigen::Vector3d::Constant(0.5);
      c[a] = s;
      pts.push_back(c);
    }
  }
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0.1, 0.9);
  for (int k = 0; k < 20; ++k) {
    pts.emplace_back(u(rng), u(rng), u(rng));
  }
  MatX3d P(Eigen::Index(pts.size()), 3);
  for (size_t k = 0; k < pts.size(); ++k) {
    P.row(Eigen::Index(k)) = pts[k].transpose();
  }
  const MatX3i H = convex_hull_3d(P);
  // a closed surface wound outward: volume 1
  EXPECT_NEAR(mesh_integrals(P, H).signed_volume, 1.0, 1e-12);
  const std::vector<HullFacet> facets = hull_facets(P, H);
  ASSERT_EQ(facets.size(), 6u);
  for (const HullFacet& f : facets) {
    EXPECT_NEAR(f.area, 1.0, 1e-12);
    EXPECT_NEAR(f.n.cwiseAbs().maxCoeff(), 1.0, 1e-12);
    EXPECT_NEAR((f.centroid - Eigen::Vector3d::Constant(0.5)).norm(), 0.5, 1e-12);
    for (const int32_t v : f.vertices) {
      EXPECT_LT(v, 14);  // corners and face centres only
    }
  }
}

TEST(ConvexHull3d, RandomPointsLieInsideTheirHullWhichIsClosed) {
  std::mt19937 rng(11);
  std::normal_distribution<double> g(0.0, 1.0);
  MatX3d P(500, 3);
  for (Eigen::Index k = 0; k < P.rows(); ++k) {
    P.row(k) << g(rng), g(rng), 0.3 * g(rng);
  }
  const MatX3i H = convex_hull_3d(P);
  ASSERT_GT(H.rows(), 20);
  // every point on the inner side of every hull triangle's plane
  for (Eigen::Index t = 0; t < H.rows(); ++t) {
    const Eigen::Vector3d a = P.row(H(t, 0)), b = P.row(H(t, 1)), c = P.row(H(t, 2));
    const Eigen::Vector3d n = (b - a).cross(c - a).normalized();
    for (Eigen::Index k = 0; k < P.rows(); ++k) {
      ASSERT_LE(n.dot(P.row(k).transpose() - a), 1e-9);
    }
  }
  // each directed edge once, its reverse once: closed and consistently wound (V - E + F = 2)
  std::set<std::pair<int, int>> edges;
  std::set<int> vertices;
  for (Eigen::Index t = 0; t < H.rows(); ++t) {
    for (int k = 0; k < 3; ++k) {
      const bool fresh = edges.insert(std::make_pair(H(t, k), H(t, (k + 1) % 3))).second;
      EXPECT_TRUE(fresh);
      vertices.insert(H(t, k));
    }
  }
  for (const auto& [a, b] : edges) {
    EXPECT_TRUE(edges.count({b, a}));
  }
  EXPECT_EQ(int64_t(vertices.size()) - int64_t(edges.size() / 2) + H.rows(), 2);
}

TEST(ConvexHull3d, FlatOrTooFewPointsGiveNoHull) {
  MatX3d flat(5, 3);
  flat << 0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0, 0.5, 0.5, 0;
  EXPECT_EQ(convex_hull_3d(flat).rows(), 0);
  EXPECT_EQ(convex_hull_3d(MatX3d(3, 3)).rows(), 0);
}

}  // namespace
}  // namespace plinth

// SPDX-License-Identifier: GPL-3.0-or-later
#include "engine/clusters.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <numeric>
#include <random>

#include "engine/datasets_path.h"
#include "engine/model.h"
#include "kernels/convex_hull_2d.h"

namespace plinth {
namespace {

// the cluster holding every face whose vertices all satisfy `where`, or -1 if they are split
int32_t cluster_of(const Mesh& m, const ClusteredModel& c,
                   const std::function<bool(const Eigen::Vector3d&)>& where) {
  int32_t id = -2;
  for (int32_t f = 0; f < m.F.rows(); ++f) {
    bool in = true;
    for (int k = 0; k < 3; ++k) {
      in = in && where(m.V.row(m.F(f, k)).transpose());
    }
    if (in) {
      const int32_t cf = c.face_cluster[size_t(f)];
      id = id == -2 ? cf : (id == cf ? id : -1);
    }
  }
  return id;
}

TEST(Clusters, CubeHasSixConvexClustersWithFourNeighbours) {
  const Model m = load_model("gen:cube");
  const ClusteredModel c = cluster_model(m.mesh);
  ASSERT_EQ(c.clusters.size(), 6u);
  for (const Cluster& k : c.clusters) {
    EXPECT_EQ(k.convexity, Convexity::kConvex) << k.id;
    ASSERT_EQ(k.neighbors.size(), 4u);
    for (const ClusterNeighbor& n : k.neighbors) {
      EXPECT_NEAR(n.shared_length, 0.1, 1e-12);
    }
    EXPECT_NEAR(k.area, 0.01, 1e-12);
    EXPECT_FALSE(k.table_leg);
    EXPECT_EQ(k.holes, 0);
    // the CoG is the face centre: on the cube's surface, half a side from its centre
    EXPECT_NEAR((k.p_MC - Eigen::Vector3d(0, 0, 0.05)).norm(), 0.05, 1e-12);
    EXPECT_NEAR(k.n_M.dot(k.p_MC - Eigen::Vector3d(0, 0, 0.05)), 0.05, 1e-12);
  }
}

TEST(Clusters, OpenTrayInnerBottomIsConcave) {
  const Model m = load_model("gen:open_tray");
  const ClusteredModel c = cluster_model(m.mesh);
  // the floor's top face lies at z = wall = 0.01, inside the walls
  const int32_t floor = cluster_of(m.mesh, c, [](const Eigen::Vector3d& p) {
    return std::abs(p.z() - 0.01) < 1e-12 && std::abs(p.x()) < 0.14 + 1e-9 &&
           std::abs(p.y()) < 0.09 + 1e-9;
  });
  ASSERT_GE(floor, 0);
  EXPECT_EQ(c.clusters[size_t(floor)].convexity, Convexity::kConcave);
  EXPECT_GT(c.clusters[size_t(floor)].n_M.z(), 0.999);
  // the outer bottom is convex
  const int32_t bottom = cluster_of(m.mesh, c, [](const Eigen::Vector3d& p) { return p.z() == 0; });
  ASSERT_GE(bottom, 0);
  EXPECT_EQ(c.clusters[size_t(bottom)].convexity, Convexity::kConvex);
}

TEST(Clusters, CylinderCapsAreConvex) {
  const Model m = load_model("gen:cylinder");
  const ClusteredModel c = cluster_model(m.mesh);
  for (double z : {0.0, 0.1}) {
    const int32_t cap = cluster_of(m.mesh, c, [z](const Eigen::Vector3d& p) { return p.z() == z; });
    ASSERT_GE(cap, 0);
    EXPECT_EQ(c.clusters[size_t(cap)].convexity, Convexity::kConvex);
    EXPECT_NEAR(std::abs(c.clusters[size_t(cap)].n_M.z()), 1.0, 1e-12);
  }
}

TEST(Clusters, FourSolesFormOneTableLegCluster) {
  for (const char* spec : {"gen:table", "gen:four_legged"}) {
    SCOPED_TRACE(spec);
    const Model m = load_model(spec);
    const ClusteredModel c = cluster_model(m.mesh);
    const int32_t soles =
        cluster_of(m.mesh, c, [](const Eigen::Vector3d& p) { return p.z() == 0; });
    ASSERT_GE(soles, 0) << "the soles are not one cluster";
    const Cluster& k = c.clusters[size_t(soles)];
    EXPECT_TRUE(k.table_leg);
    EXPECT_EQ(k.parts, 4);
    EXPECT_EQ(k.convexity, Convexity::kConvex);
    EXPECT_NEAR(k.n_M.z(), -1.0, 1e-12);
    EXPECT_NEAR(k.p_MC.z(), 0.0, 1e-12);
    EXPECT_NEAR(k.p_MC.y(), 0.0, 1e-12);  // symmetric: the CoG sits between the feet
    EXPECT_EQ(int64_t(c.clusters.size()), c.planar_clusters - 3);
  }
}

TEST(Clusters, SupportRegionOfTheSolesIsTheirJointHull) {
  // soles at the corners of a 1.2 x 0.8 table, inset 0.05: the hull spans 1.1 x 0.7
  const Model m = load_model("gen:table");
  const ClusteredModel c = cluster_model(m.mesh);
  const int32_t soles = cluster_of(m.mesh, c, [](const Eigen::Vector3d& p) { return p.z() == 0; });
  ASSERT_GE(soles, 0);
  const Cluster& k = c.clusters[size_t(soles)];
  ASSERT_EQ(k.hull.size(), 4u);
  EXPECT_NEAR(polygon_area(k.hull), 1.1 * 0.7, 1e-12);
  EXPECT_NEAR(k.rectangle.size.prod(), 1.1 * 0.7, 1e-12);
  EXPECT_NEAR(std::max(k.rectangle.size.x(), k.rectangle.size.y()), 1.1, 1e-12);
  EXPECT_TRUE(k.u_M.cross(k.w_M).isApprox(k.n_M, 1e-12));
  EXPECT_TRUE(k.contact);
}

TEST(Clusters, TinyClustersAreNotContactCandidates) {
  // legs 1.5 mm wide and 1 mm high under a 0.2 m body: their faces are under 1/1000 of the
  // body's largest face
  const Model m = load_model("gen:four_legged:leg=0.0015,leg_height=0.001");
  const ClusteredModel c = cluster_model(m.mesh);
  int small = 0;
  for (const Cluster& k : c.clusters) {
    double largest = 0;
    for (const Cluster& j : c.clusters) {
      largest = std::max(largest, j.area);
    }
    EXPECT_EQ(k.contact, k.area >= 1e-3 * largest);
    small += k.contact ? 0 : 1;
  }
  EXPECT_GT(small, 0);
}

TEST(Clusters, TableTopIsNotMergedWithItsUnderside) {
  // the top (up) and the underside (down) are parallel planes 4 cm apart: no table leg
  const Model m = load_model("gen:table");
  const ClusteredModel c = cluster_model(m.mesh);
  int legs = 0;
  for (const Cluster& k : c.clusters) {
    legs += k.table_leg ? 1 : 0;
  }
  EXPECT_EQ(legs, 1);
}

TEST(Clusters, PlateWithAHoleHasOneInnerBoundary) {
  const Model m = load_model("gen:plate_with_hole");
  const ClusteredModel c = cluster_model(m.mesh);
  const int32_t top = cluster_of(m.mesh, c, [](const Eigen::Vector3d& p) { return p.z() == 0.02; });
  ASSERT_GE(top, 0);
  EXPECT_EQ(c.clusters[size_t(top)].holes, 1);
  const int32_t side =
      cluster_of(m.mesh, c, [](const Eigen::Vector3d& p) { return p.x() == 0.15; });
  ASSERT_GE(side, 0);
  EXPECT_EQ(c.clusters[size_t(side)].holes, 0);
}

// a flat plate of n x n squares of 1 cm in z = 0, two triangles each, wound up, but for the
// squares `gone` lists as (column, row)
Mesh plate_without(int n, const std::vector<std::pair<int, int>>& gone) {
  Mesh m;
  m.V.resize((n + 1) * (n + 1), 3);
  const auto vertex = [&](int i, int j) { return j * (n + 1) + i; };
  for (int j = 0; j <= n; ++j) {
    for (int i = 0; i <= n; ++i) {
      m.V.row(vertex(i, j)) = Eigen::RowVector3d(0.01 * i, 0.01 * j, 0);
    }
  }
  std::vector<Eigen::RowVector3i> faces;
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      if (std::find(gone.begin(), gone.end(), std::pair{i, j}) == gone.end()) {
        faces.emplace_back(vertex(i, j), vertex(i + 1, j), vertex(i + 1, j + 1));
        faces.emplace_back(vertex(i, j), vertex(i + 1, j + 1), vertex(i, j + 1));
      }
    }
  }
  m.F.resize(Eigen::Index(faces.size()), 3);
  for (size_t f = 0; f < faces.size(); ++f) {
    m.F.row(Eigen::Index(f)) = faces[f];
    m.face_source.push_back(int64_t(f));
  }
  m.face_part.assign(faces.size(), 0);
  m.part_names = {"plate"};
  m.file_faces = int64_t(faces.size());
  return m;
}

// mesh with vertex v numbered perm[v] instead (the same positions and faces)
Mesh renumbered(const Mesh& mesh, const std::vector<int32_t>& perm) {
  Mesh out = mesh;
  for (Eigen::Index v = 0; v < mesh.V.rows(); ++v) {
    out.V.row(perm[size_t(v)]) = mesh.V.row(v);
  }
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
    for (int k = 0; k < 3; ++k) {
      out.F(f, k) = perm[size_t(mesh.F(f, k))];
    }
  }
  return out;
}

TEST(Clusters, HolesPinchedAtAVertexCountWhateverTheVertexNumbers) {
  // a hole touching a notch in the border at one corner, and two holes touching each other at
  // one corner: each hole a loop of its own, however the vertices are numbered (the loops meet
  // at the pinch, where a walk along the border has two ways on)
  const int n = 5;
  const std::vector<std::pair<int, int>> notched = {{0, 0}, {1, 1}};
  const std::vector<std::pair<int, int>> twin_holes = {{1, 1}, {2, 2}};
  std::vector<int32_t> perm(size_t((n + 1) * (n + 1)));
  std::iota(perm.begin(), perm.end(), 0);
  std::mt19937 random(7);
  for (int trial = 0; trial < 24; ++trial) {
    for (const auto& [gone, holes] : {std::pair{notched, 1}, std::pair{twin_holes, 2}}) {
      const ClusteredModel c = cluster_model(renumbered(plate_without(n, gone), perm));
      ASSERT_EQ(c.clusters.size(), 1u);
      EXPECT_EQ(c.clusters[0].holes, holes) << "trial " << trial;
    }
    std::shuffle(perm.begin(), perm.end(), random);
  }
}

TEST(Clusters, RealModelGivesTheSameClustersAndHolesWhateverTheVertexNumbers) {
  const auto root = shared_datasets();
  if (!root) {
    GTEST_SKIP() << "shared datasets folder not found (set PLINTH_DATASETS)";
  }
  // PSB fish7's clusters pinch at vertices in several places (a random numbering changed the
  // holes of 8 of its clusters when the loops were chained by a hash of the vertices): its
  // vertices numbered at random must give the same clusters and holes
  LoadOptions o;
  o.longest_side = 0.3;
  const Model m = load_model((*root / "psb/fish7.off").string(), o);
  std::vector<int32_t> perm(size_t(m.mesh.V.rows()));
  std::iota(perm.begin(), perm.end(), 0);
  std::shuffle(perm.begin(), perm.end(), std::mt19937(11));
  const ClusteredModel a = cluster_model(m.mesh);
  const ClusteredModel b = cluster_model(renumbered(m.mesh, perm));
  ASSERT_EQ(a.face_cluster, b.face_cluster);
  int holes = 0;
  for (size_t c = 0; c < a.clusters.size(); ++c) {
    EXPECT_EQ(a.clusters[c].holes, b.clusters[c].holes) << "cluster " << c;
    holes += a.clusters[c].holes;
  }
  EXPECT_GT(holes, 0);
}

TEST(Clusters, SameClustersEveryRun) {
  const Model m = load_model("gen:mug:segments=64");
  const ClusteredModel a = cluster_model(m.mesh);
  const ClusteredModel b = cluster_model(m.mesh);
  EXPECT_EQ(a.face_cluster, b.face_cluster);
}

TEST(Clusters, RealModelsCoverAllFaces) {
  const auto root = shared_datasets();
  if (!root) {
    GTEST_SKIP() << "shared datasets folder not found (set PLINTH_DATASETS)";
  }
  // the YCB mug, and PSB models with open borders and non-manifold edges
  std::vector<std::string> files = {(*root / "ycb/025_mug.ply").string()};
  int psb_open_nonmanifold = 0;
  for (const auto& e : std::filesystem::directory_iterator(*root / "psb")) {
    LoadOptions o;
    o.longest_side = 0.3;
    const Model m = load_model(e.path().string(), o);
    if (m.stats.border_edges > 0 && m.stats.nonmanifold_edges > 0 && psb_open_nonmanifold < 3) {
      files.push_back(e.path().string());
      ++psb_open_nonmanifold;
    }
  }
  ASSERT_EQ(psb_open_nonmanifold, 3);
  std::sort(files.begin() + 1, files.end());
  for (const std::string& file : files) {
    SCOPED_TRACE(file);
    LoadOptions o;
    o.longest_side = file.find("/psb/") != std::string::npos ? 0.3 : 0.0;
    const Model m = load_model(file, o);
    const ClusteredModel c = cluster_model(m.mesh);
    std::vector<int64_t> count(c.clusters.size(), 0);
    for (int32_t id : c.face_cluster) {
      ASSERT_GE(id, 0);
      ASSERT_LT(id, int32_t(c.clusters.size()));
      ++count[size_t(id)];
    }
    for (size_t k = 0; k < count.size(); ++k) {
      EXPECT_EQ(count[k], int64_t(c.clusters[k].faces.size()));
      EXPECT_GT(count[k], 0);
    }
  }
}

}  // namespace
}  // namespace plinth

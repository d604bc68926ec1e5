// SPDX-License-Identifier: GPL-3.0-or-later
#include "kernels/planar_clusters.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <numeric>
#include <random>
#include <set>
#include <stdexcept>

#include "engine/datasets_path.h"
#include "engine/model.h"
#include "kernels/cluster_bounds.h"
#include "tests/kernels/test_meshes.h"

namespace plinth {
namespace {

PlanarClusters cluster(const Mesh& m, const PlanarClusterOptions& o = {}) {
  return planar_clusters(m.V, m.F, face_adjacency(m.F, m.V.rows()), o);
}

// cluster(m) with the pool limited to `threads`
PlanarClusters cluster_on_threads(const Mesh& m, size_t threads) {
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
  return cluster(m);
}

// an n by n grid over the unit square, each vertex at height(x, y) plus a jitter of up to
// 0.1 mm drawn from `seed`
template <class Height>
Mesh jittered_grid(int n, unsigned seed, Height height) {
  Mesh m;
  m.V.resize((n + 1) * (n + 1), 3);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> bump(-1e-4, 1e-4);
  for (int i = 0; i <= n; ++i) {
    for (int j = 0; j <= n; ++j) {
      const double x = double(i) / n, y = double(j) / n;
      m.V.row(i * (n + 1) + j) << x, y, height(x, y) + bump(rng);
    }
  }
  m.F = test::grid_faces(n);
  return m;
}

// the largest slab and face angle over all clusters, recomputed from the vertices: each
// cluster's plane fitted afresh, independent of the kernel's bookkeeping
void worst_cluster(const Mesh& m, const PlanarClusters& c, double& slab, double& angle) {
  const ClusterBounds b = measure_cluster_bounds(m.V, m.F, c.face_cluster);
  slab = b.max_slab;
  angle = b.max_angle;
}

TEST(PlanarClusters, CubeHasSixClustersOfTwoFaces) {
  const Model m = load_model("gen:cube");
  const PlanarClusters c = cluster(m.mesh);
  EXPECT_EQ(c.num_clusters, 6);
  std::map<int32_t, int> sizes;
  for (int32_t id : c.face_cluster) {
    ++sizes[id];
  }
  for (const auto& [id, n] : sizes) {
    EXPECT_EQ(n, 2);
  }
}

TEST(PlanarClusters, TableTopIsOneClusterDespiteItsGrid) {
  // the box union splits the top into 25 grid cells (50 triangles): one plane
  const Model m = load_model("gen:table");
  const PlanarClusters c = cluster(m.mesh);
  std::set<int32_t> top;
  for (int32_t f = 0; f < m.mesh.F.rows(); ++f) {
    bool at_top = true;
    for (int k = 0; k < 3; ++k) {
      at_top = at_top && std::abs(m.mesh.V(m.mesh.F(f, k), 2) - 0.75) < 1e-12;
    }
    if (at_top) {
      top.insert(c.face_cluster[size_t(f)]);
    }
  }
  EXPECT_EQ(top.size(), 1u);
  // six faces of the top slab's outline, four feet, 16 leg sides, the top's underside
  EXPECT_EQ(c.num_clusters, 6 + 4 + 16);
}

TEST(PlanarClusters, CoplanarFacesJoinBeforeTheQueue) {
  // the table top's 50 triangles lie in one plane exactly: the pre-pass joins them, and of
  // the cube's 12 faces each side's two (6 merges) and nothing else
  const Model table = load_model("gen:table");
  const PlanarClusters t = cluster(table.mesh);
  EXPECT_GE(t.coplanar_merges, 49);
  EXPECT_LE(t.coplanar_merges, t.merges);
  const PlanarClusters cube = cluster(load_model("gen:cube").mesh);
  EXPECT_EQ(cube.coplanar_merges, 6);
  EXPECT_EQ(cube.merges, 6);
}

// a strip of `segments` squares of side `side` along an arc, each turned by `step` radians
// from the one before (two triangles a square)
Mesh bent_strip(int segments, double side, double step) {
  Mesh m;
  m.V.resize(2 * (segments + 1), 3);
  double x = 0, z = 0;
  for (int i = 0; i <= segments; ++i) {
    m.V.row(2 * i) << x, 0, z;
    m.V.row(2 * i + 1) << x, side, z;
    x += side * std::cos(i * step);
    z += side * std::sin(i * step);
  }
  m.F.resize(2 * segments, 3);
  for (int i = 0; i < segments; ++i) {
    m.F.row(2 * i) << 2 * i, 2 * i + 2, 2 * i + 3;
    m.F.row(2 * i + 1) << 2 * i, 2 * i + 3, 2 * i + 1;
  }
  return m;
}

// a strip of `segments` squares of side `side`, tilted by +tilt and -tilt in turn (a zigzag
// roof; two triangles a square)
Mesh zigzag_strip(int segments, double side, double tilt) {
  Mesh m;
  m.V.resize(2 * (segments + 1), 3);
  for (int i = 0; i <= segments; ++i) {
    const double x = i * side * std::cos(tilt), z = i % 2 == 0 ? 0.0 : side * std::sin(tilt);
    m.V.row(2 * i) << x, 0, z;
    m.V.row(2 * i + 1) << x, side, z;
  }
  m.F.resize(2 * segments, 3);
  for (int i = 0; i < segments; ++i) {
    m.F.row(2 * i) << 2 * i, 2 * i + 2, 2 * i + 3;
    m.F.row(2 * i + 1) << 2 * i, 2 * i + 3, 2 * i + 1;
  }
  return m;
}

TEST(PlanarClusters, AMergeAcrossASharpCreaseIsRefusedWithoutAMemberScan) {
  // 1 mm squares at +35 and -35 degrees: two neighbours fit a slab of 0.6 mm, but their faces
  // lie 35 degrees off the plane between them, past the 30 degree bound. The cone bound cannot
  // decide that (it only ever proves a merge within the bounds); each square's mean face normal
  // does, so no merge needs its members scanned
  const Mesh m = zigzag_strip(40, 0.001, 35 * std::numbers::pi / 180);
  const PlanarClusters c = cluster(m);
  EXPECT_EQ(c.num_clusters, 40);
  EXPECT_EQ(c.coplanar_merges, 40);
  EXPECT_GE(c.refusals, 39);
  EXPECT_EQ(c.exact_checks, 0);
  // at 25 degrees the squares pair up within the bounds
  const Mesh gentle_strip = zigzag_strip(40, 0.001, 25 * std::numbers::pi / 180);
  const PlanarClusters gentle = cluster(gentle_strip);
  EXPECT_LT(gentle.num_clusters, 40);
  double slab, angle;
  worst_cluster(gentle_strip, gentle, slab, angle);
  EXPECT_LE(angle, PlanarClusterOptions{}.max_angle + 1e-12);
}

TEST(PlanarClusters, APatchThatCreepsPastTheSlabIsLeftToTheQueue) {
  // each square is within rounding of its neighbour's plane (1.4e-6 rad, 3 nm), so the
  // pre-pass links all 6,000, yet the arc sags by about 13 mm over its 12 m: the patch must
  // not stand
  const Mesh m = bent_strip(6000, 0.002, 1.4e-6);
  const PlanarClusters c = cluster(m);
  EXPECT_EQ(c.coplanar_merges, 0);
  EXPECT_GT(c.num_clusters, 1);
  double slab, angle;
  worst_cluster(m, c, slab, angle);
  EXPECT_LE(slab, 0.005 + 1e-12);
  // a strip that does not bend is one patch
  const Mesh flat = bent_strip(300, 0.002, 0);
  const PlanarClusters f = cluster(flat);
  EXPECT_EQ(f.num_clusters, 1);
  EXPECT_EQ(f.coplanar_merges, int64_t(flat.F.rows()) - 1);
}

TEST(PlanarClusters, APatchThatCreepsAcrossPartsGoesWholeToItsLowestFacesPart) {
  // 40,000 faces in one creeping patch, large enough for four parts: the patch (and so every
  // face, once it is left as single faces) goes to the part of its lowest face, leaving the
  // other three parts empty; the clusters still keep the bounds, cover every face and are the
  // same on one thread and two
  const Mesh m = bent_strip(20000, 0.002, 1.4e-6);
  ASSERT_EQ(planar_cluster_parts(m.F.rows()), 4);
  const PlanarClusters one = cluster_on_threads(m, 1);
  const PlanarClusters two = cluster_on_threads(m, 2);
  EXPECT_EQ(two.coplanar_merges, 0);
  EXPECT_GT(two.num_clusters, 1);
  EXPECT_EQ(one.face_cluster, two.face_cluster);
  EXPECT_EQ(std::count(two.face_cluster.begin(), two.face_cluster.end(), -1), 0);
  double slab, angle;
  worst_cluster(m, two, slab, angle);
  EXPECT_LE(slab, 0.005 + 1e-12);
  EXPECT_LE(angle, PlanarClusterOptions{}.max_angle + 1e-12);
  // the same strip unbent: one patch that stands, one cluster
  const Mesh flat = bent_strip(20000, 0.002, 0);
  const PlanarClusters f = cluster(flat);
  EXPECT_EQ(f.num_clusters, 1);
  EXPECT_EQ(f.coplanar_merges, int64_t(flat.F.rows()) - 1);
}

TEST(PlanarClusters, CylinderCapsAreWholeAndSidesKeepTheBounds) {
  const Model m = load_model("gen:cylinder");
  const PlanarClusterOptions o;
  const PlanarClusters c = cluster(m.mesh, o);
  // each cap: all its fan triangles in one cluster holding nothing else
  for (double z : {0.0, 0.1}) {
    std::set<int32_t> ids;
    int cap_faces = 0;
    for (int32_t f = 0; f < m.mesh.F.rows(); ++f) {
      bool on = true;
      for (int k = 0; k < 3; ++k) {
        on = on && m.mesh.V(m.mesh.F(f, k), 2) == z;
      }
      if (on) {
        ids.insert(c.face_cluster[size_t(f)]);
        ++cap_faces;
      }
    }
    ASSERT_EQ(ids.size(), 1u);
    EXPECT_EQ(std::count(c.face_cluster.begin(), c.face_cluster.end(), *ids.begin()), cap_faces);
  }
  // the side's 32 facets 11.25 degrees apart: 4 or 5 per cluster fit 30 degrees and 5 mm
  EXPECT_GE(c.num_clusters, 2 + 32 / 5);
  EXPECT_LE(c.num_clusters, 2 + 32 / 3);
  double slab, angle;
  worst_cluster(m.mesh, c, slab, angle);
  EXPECT_LE(slab, o.thickness + 1e-12);
  EXPECT_LE(angle, o.max_angle + 1e-12);
}

TEST(PlanarClusters, BoundsHoldOnGeneratedModels) {
  for (const char* spec : {"gen:mug", "gen:mug:segments=128", "gen:four_legged", "gen:shelf",
                           "gen:tilted_plane", "gen:open_tray"}) {
    SCOPED_TRACE(spec);
    const Model m = load_model(spec);
    for (double t : {0.005, 0.001}) {
      PlanarClusterOptions o;
      o.thickness = t;
      const PlanarClusters c = cluster(m.mesh, o);
      double slab, angle;
      worst_cluster(m.mesh, c, slab, angle);
      EXPECT_LE(slab, t + 1e-12);
      EXPECT_LE(angle, o.max_angle + 1e-12);
      EXPECT_LT(c.num_clusters, m.mesh.F.rows());
    }
  }
}

TEST(PlanarClusters, AngleBoundStopsWrappingAroundAThinHandle) {
  // a 3 x 2 mm handle: a 5 mm slab alone lets clusters wrap around it
  const Model m = load_model("gen:mug:segments=64,handle_size=0.003");
  PlanarClusterOptions loose;
  loose.max_angle = std::numbers::pi;
  const PlanarClusters without = cluster(m.mesh, loose);
  const PlanarClusters with = cluster(m.mesh);
  double slab, angle;
  worst_cluster(m.mesh, without, slab, angle);
  EXPECT_GT(angle, std::numbers::pi / 2);  // some cluster holds faces facing apart
  worst_cluster(m.mesh, with, slab, angle);
  EXPECT_LE(angle, PlanarClusterOptions{}.max_angle + 1e-12);
  EXPECT_GT(with.num_clusters, without.num_clusters);
}

TEST(PlanarClusters, SameClustersForOneAndTwoThreads) {
  // over 16k faces: clustered in two parts; over 64k: in eight, whose borders merge level by
  // level, the subtrees of a level at once when threads allow
  for (const auto& [spec, parts] :
       {std::pair{"gen:mug:segments=1024", 2}, std::pair{"gen:mug:segments=4096", 8}}) {
    SCOPED_TRACE(spec);
    const Model m = load_model(spec);
    ASSERT_EQ(planar_cluster_parts(m.mesh.F.rows()), parts);
    const PlanarClusters one = cluster_on_threads(m.mesh, 1);
    const PlanarClusters two = cluster_on_threads(m.mesh, 2);
    EXPECT_EQ(one.face_cluster, two.face_cluster);
    EXPECT_EQ(one.num_clusters, two.num_clusters);
    // every merge, across part borders too, leaves one cluster fewer; the ids are those of the
    // clusters, 0 to num_clusters - 1 in the order of their lowest faces
    EXPECT_EQ(two.num_clusters, m.mesh.F.rows() - two.merges);
    int32_t next_id = 0;
    for (const int32_t id : two.face_cluster) {
      ASSERT_LE(id, next_id);
      next_id = std::max(next_id, id + 1);
    }
    EXPECT_EQ(next_id, two.num_clusters);
    // the borders between parts keep the bounds too
    double slab, angle;
    worst_cluster(m.mesh, two, slab, angle);
    EXPECT_LE(slab, 0.005 + 1e-12);
    EXPECT_LE(angle, PlanarClusterOptions{}.max_angle + 1e-12);
  }
}

TEST(PlanarClusters, ABumpyPlaneInEightPartsIsOneCluster) {
  // a 1 m square of 72,200 triangles, its heights jittered by up to 0.1 mm (so nearly every
  // merge goes through the queues): one plane within every bound, so one cluster, if every
  // border of the eight parts is merged at its level
  const Mesh m = jittered_grid(190, 7, [](double, double) { return 0.0; });
  ASSERT_EQ(planar_cluster_parts(m.F.rows()), 8);
  const PlanarClusters c = cluster(m);
  EXPECT_LT(c.coplanar_merges, 100);
  EXPECT_EQ(c.num_clusters, 1);
}

TEST(PlanarClusters, ABumpyPlaneWithItsFacesShuffledIsOneCluster) {
  // the faces in random order: a part's lowest face is anywhere in it, so the merges across
  // part borders link a cluster's root under a higher slot, and at the next level that one
  // under another; every face must still be numbered by the one cluster's root
  Mesh m = jittered_grid(130, 7, [](double, double) { return 0.0; });
  std::vector<int> order(size_t(m.F.rows()));
  std::iota(order.begin(), order.end(), 0);
  std::shuffle(order.begin(), order.end(), std::mt19937(3));
  MatX3i shuffled(m.F.rows(), 3);
  for (size_t i = 0; i < order.size(); ++i) {
    shuffled.row(Eigen::Index(i)) = m.F.row(order[i]);
  }
  m.F = shuffled;
  ASSERT_EQ(planar_cluster_parts(m.F.rows()), 4);
  const PlanarClusters c = cluster(m);
  EXPECT_EQ(c.num_clusters, 1);
  EXPECT_EQ(c.num_clusters, m.F.rows() - c.merges);
  EXPECT_EQ(std::count(c.face_cluster.begin(), c.face_cluster.end(), 0), m.F.rows());
}

TEST(PlanarClusters, APlaneIsFittedOnlyToAPairThatIsNext) {
  // a wavy sheet of 7,200 triangles, its heights jittered: clusters grow through thousands of
  // merges and meet hundreds of refusals. The lazy queue fits a pair's plane only when the
  // pair's key is the least and its clusters are as they were when that key was set (else it
  // is re-keyed first, from its clusters as they are), so nearly every fit decides the pair: a
  // merge or a refusal. A fit of a pair whose cluster has grown since its key was set would
  // mostly find it dearer than the queue's next entry and send it back
  const Mesh m = jittered_grid(60, 11, [](double x, double y) {
    return 0.03 * std::sin(4 * std::numbers::pi * x) * std::cos(4 * std::numbers::pi * y);
  });
  const PlanarClusters c = cluster(m);
  const int64_t queue_merges = c.merges - c.coplanar_merges;
  EXPECT_GT(queue_merges, 5000);
  EXPECT_GT(c.refusals, 200);
  // fits that sent their pair back to the queue
  const int64_t sent_back = c.fits - queue_merges - c.refusals;
  EXPECT_GE(sent_back, 0);
  EXPECT_LT(sent_back, c.fits / 100);
}

TEST(PlanarClusters, TheAdjacencyBesideThePlanesGivesWhatTheCallsInTurnGive) {
  // eight parts and a mesh of one part, on two threads: the adjacency built beside the faces'
  // planes is face_adjacency's, and the clusters planar_clusters' with it
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 2);
  for (const char* spec : {"gen:mug:segments=4096", "gen:table"}) {
    SCOPED_TRACE(spec);
    const Model m = load_model(spec);
    const FaceAdjacency adj = face_adjacency(m.mesh.F, m.mesh.V.rows());
    const PlanarClusters alone = planar_clusters(m.mesh.V, m.mesh.F, adj);
    const AdjacentPlanarClusters both = adjacent_planar_clusters(m.mesh.V, m.mesh.F);
    EXPECT_EQ(both.adjacency.neighbor_offsets, adj.neighbor_offsets);
    EXPECT_EQ(both.adjacency.neighbors, adj.neighbors);
    EXPECT_EQ(both.adjacency.neighbor_edges, adj.neighbor_edges);
    EXPECT_EQ(both.adjacency.face_edges, adj.face_edges);
    EXPECT_EQ(both.clusters.face_cluster, alone.face_cluster);
    EXPECT_EQ(both.clusters.num_clusters, alone.num_clusters);
    EXPECT_EQ(both.clusters.merges, alone.merges);
    EXPECT_EQ(both.clusters.queue_pops, alone.queue_pops);
  }
}

TEST(PlanarClusters, PlanarFacesOfOtherFacesAreRefused) {
  const Model cube = load_model("gen:cube");
  const Model table = load_model("gen:table");
  const FaceAdjacency adj = face_adjacency(table.mesh.F, table.mesh.V.rows());
  EXPECT_THROW(planar_clusters(planar_faces(cube.mesh.V, cube.mesh.F), table.mesh.F, adj),
               std::invalid_argument);
  // the same faces' planes are taken
  EXPECT_EQ(
      planar_clusters(planar_faces(table.mesh.V, table.mesh.F), table.mesh.F, adj).face_cluster,
      planar_clusters(table.mesh.V, table.mesh.F, adj).face_cluster);
}

TEST(PlanarClusters, PartsDependOnSizeOnly) {
  EXPECT_EQ(planar_cluster_parts(100), 1);
  EXPECT_EQ(planar_cluster_parts(2 * kFacesPerPart), 2);
  EXPECT_EQ(planar_cluster_parts(95000), 8);
  EXPECT_EQ(planar_cluster_parts(10000000), 8);
}

// FNV-1a over a clustering's face clusters
uint64_t cluster_hash(const PlanarClusters& c) {
  uint64_t h = 14695981039346656037ull;
  for (const int32_t id : c.face_cluster) {
    h = (h ^ uint32_t(id)) * 1099511628211ull;
  }
  return h;
}

#if defined(__x86_64__) && !defined(__FMA__)
TEST(PlanarClusters, TheMergeOrderIsPinned) {
  // The clusters, merges, queue pops and fits of two meshes as this version of the kernel makes
  // them: a jittered wavy sheet in two parts (no coplanar faces: its pairs keyed in the pass
  // that makes its records) and a generated mug (coplanar patches: its pairs keyed from the
  // pair lists). A change that should leave every merge where it was (a faster queue, keys
  // made elsewhere or two at a time) must leave these as they are; one that moves a merge (a
  // key's bound, a tie, a part split) changes them, and then kPlanarClustersVersion must change
  // with them, so that cached clusters are made again. (x86-64 without FMA, as built here: a
  // contracted multiply-add rounds differently)
  const Mesh sheet = jittered_grid(100, 5, [](double x, double y) {
    return 0.03 * std::sin(4 * std::numbers::pi * x) * std::cos(3 * std::numbers::pi * y);
  });
  const Model mug = load_model("gen:mug:segments=1024");
  ASSERT_EQ(planar_cluster_parts(sheet.F.rows()), 2);
  ASSERT_EQ(planar_cluster_parts(mug.mesh.F.rows()), 2);
  struct Pin {
    const Mesh* mesh;
    uint64_t hash;
    int32_t clusters;
    int64_t merges, pops, fits;
  };
  for (const Pin& pin : {Pin{&sheet, 15092780770369335350ull, 202, 19798, 77501, 20365},
                         Pin{&mug.mesh, 17539160680228982839ull, 47, 16429, 13817, 2225}}) {
    for (const size_t threads : {1, 2}) {
      SCOPED_TRACE(threads);
      const PlanarClusters c = cluster_on_threads(*pin.mesh, threads);
      EXPECT_EQ(cluster_hash(c), pin.hash);
      EXPECT_EQ(c.num_clusters, pin.clusters);
      EXPECT_EQ(c.merges, pin.merges);
      EXPECT_EQ(c.queue_pops, pin.pops);
      EXPECT_EQ(c.fits, pin.fits);
    }
  }
}
#endif

TEST(PlanarClusters, SameResultEveryRun) {
  const Model m = load_model("gen:mug:segments=96");
  const PlanarClusters a = cluster(m.mesh);
  const PlanarClusters b = cluster(m.mesh);
  EXPECT_EQ(a.face_cluster, b.face_cluster);
}

TEST(PlanarClusters, RealScansKeepTheBoundsAndCoverAllFaces) {
  const auto root = shared_datasets();
  if (!root) {
    GTEST_SKIP() << "shared datasets folder not found (set PLINTH_DATASETS)";
  }
  for (const char* file : {"ycb/025_mug.ply", "objects/duck.obj", "psb/fish0.off"}) {
    SCOPED_TRACE(file);
    LoadOptions lo;
    // PSB models and the duck have no metric units: give them a 0.3 m longest side
    lo.longest_side = std::string(file).rfind("ycb", 0) == 0 ? 0.0 : 0.3;
    const Model m = load_model((*root / file).string(), lo);
    const PlanarClusters c = cluster(m.mesh);
    ASSERT_EQ(c.face_cluster.size(), size_t(m.mesh.F.rows()));
    EXPECT_EQ(*std::min_element(c.face_cluster.begin(), c.face_cluster.end()), 0);
    EXPECT_EQ(*std::max_element(c.face_cluster.begin(), c.face_cluster.end()), c.num_clusters - 1);
    double slab, angle;
    worst_cluster(m.mesh, c, slab, angle);
    EXPECT_LE(slab, 0.005 + 1e-12);
    EXPECT_LE(angle, PlanarClusterOptions{}.max_angle + 1e-12);
    EXPECT_LT(c.num_clusters, m.mesh.F.rows() / 4);
  }
}

}  // namespace
}  // namespace plinth

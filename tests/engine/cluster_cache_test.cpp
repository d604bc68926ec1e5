// SPDX-License-Identifier: GPL-3.0-or-later
#include "engine/cluster_cache.h"

#include <gtest/gtest.h>

#include <fstream>

#include "engine/clusters.h"
#include "engine/model.h"
#include "tests/test_files.h"

namespace plinth {
namespace {

namespace fs = std::filesystem;

// the one entry in the cache folder
fs::path only_entry(const fs::path& dir) {
  std::vector<fs::path> found;
  for (const auto& e : fs::directory_iterator(dir)) {
    found.push_back(e.path());
  }
  EXPECT_EQ(found.size(), 1u);
  return found.empty() ? fs::path() : found[0];
}

TEST(ClusterCache, SecondRunHitsAndEqualsAFreshRun) {
  const Model m = load_model("gen:mug:segments=64");
  const fs::path dir = test::temp_dir() / "cache";
  const ClusteredModel fresh = cluster_model(m.mesh);
  EXPECT_EQ(fresh.cache, CacheResult::kNone);
  const ClusteredModel first = cluster_model(m.mesh, {}, dir);
  EXPECT_EQ(first.cache, CacheResult::kStored);
  const ClusteredModel second = cluster_model(m.mesh, {}, dir);
  EXPECT_EQ(second.cache, CacheResult::kHit);
  EXPECT_EQ(second.face_cluster, fresh.face_cluster);
  ASSERT_EQ(second.clusters.size(), fresh.clusters.size());
  for (size_t k = 0; k < fresh.clusters.size(); ++k) {
    EXPECT_EQ(second.clusters[k].convexity, fresh.clusters[k].convexity);
    EXPECT_EQ(second.clusters[k].faces, fresh.clusters[k].faces);
  }
}

TEST(ClusterCache, TheAdjacencyComesBackOnAMissAndOnAHit) {
  // computed with the clusters on a miss (beside the faces' planes), alone on a hit: both
  // face_adjacency's
  const Model m = load_model("gen:mug:segments=64");
  const FaceAdjacency expected = face_adjacency(m.mesh.F, m.mesh.V.rows());
  const fs::path dir = test::temp_dir() / "cache";
  for (const CacheResult want : {CacheResult::kStored, CacheResult::kHit}) {
    CacheResult got = CacheResult::kNone;
    FaceAdjacency adj;
    const PlanarClusters pc = cached_planar_clusters(m.mesh, {}, dir, got, adj);
    EXPECT_EQ(got, want);
    EXPECT_EQ(adj.neighbor_offsets, expected.neighbor_offsets);
    EXPECT_EQ(adj.neighbors, expected.neighbors);
    EXPECT_EQ(adj.face_edges, expected.face_edges);
    EXPECT_EQ(pc.face_cluster, planar_clusters(m.mesh.V, m.mesh.F, expected).face_cluster);
  }
}

TEST(ClusterCache, OtherThresholdsOrContentAreOtherEntries) {
  const Model m = load_model("gen:cylinder");
  const fs::path dir = test::temp_dir() / "cache";
  ClusterOptions thin;
  thin.planar.thickness = 0.001;
  EXPECT_EQ(cluster_model(m.mesh, {}, dir).cache, CacheResult::kStored);
  EXPECT_EQ(cluster_model(m.mesh, thin, dir).cache, CacheResult::kStored);
  Mesh moved = m.mesh;
  moved.V(0, 0) += 1e-9;
  EXPECT_NE(planar_clusters_key(moved, {}), planar_clusters_key(m.mesh, {}));
  EXPECT_EQ(cluster_model(moved, {}, dir).cache, CacheResult::kStored);
}

TEST(ClusterCache, CorruptOrTruncatedEntriesAreRebuilt) {
  const Model m = load_model("gen:table");
  const fs::path dir = test::temp_dir() / "cache";
  const ClusteredModel fresh = cluster_model(m.mesh, {}, dir);
  const fs::path entry = only_entry(dir);
  const auto size = fs::file_size(entry);

  // a flipped byte in the ids: the checksum catches it
  {
    std::fstream f(entry, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(std::streamoff(size / 2));
    f.put('\x7f');
  }
  ClusteredModel again = cluster_model(m.mesh, {}, dir);
  EXPECT_EQ(again.cache, CacheResult::kReplaced);
  EXPECT_EQ(again.face_cluster, fresh.face_cluster);
  EXPECT_EQ(cluster_model(m.mesh, {}, dir).cache, CacheResult::kHit);

  // truncated, then emptied
  fs::resize_file(entry, size - 5);
  EXPECT_EQ(cluster_model(m.mesh, {}, dir).cache, CacheResult::kReplaced);
  fs::resize_file(entry, 0);
  again = cluster_model(m.mesh, {}, dir);
  EXPECT_EQ(again.cache, CacheResult::kReplaced);
  EXPECT_EQ(again.face_cluster, fresh.face_cluster);
  EXPECT_EQ(fs::file_size(entry), size);
}

// (found by the cache_entry fuzzer: an intact entry counting more clusters than its faces use
// left clusters without faces, and their parameters read past an empty list)
TEST(ClusterCache, IntactEntriesWhoseLabelsDoNotAddUpAreRebuilt) {
  const Model m = load_model("gen:table");
  const fs::path dir = test::temp_dir() / "cache";
  const ClusteredModel fresh = cluster_model(m.mesh, {}, dir);
  const fs::path entry =
      cache_entry_path(dir, kPlanarClustersEntry, planar_clusters_key(m.mesh, {}));
  ASSERT_TRUE(fs::exists(entry));
  const int32_t faces = int32_t(m.mesh.F.rows());
  ASSERT_GT(fresh.planar_clusters, 2);
  // each payload checksummed as intact: the count, then a label per face
  const auto labels = [&](int32_t count, const std::vector<int32_t>& label) {
    std::string payload(reinterpret_cast<const char*>(&count), 4);
    payload.append(reinterpret_cast<const char*>(label.data()), label.size() * 4);
    return payload;
  };
  const std::vector<int32_t> zeros(size_t(faces), 0);
  std::vector<int32_t> skips(size_t(faces), 0);
  skips.back() = 2;  // label 1 is never used
  std::vector<int32_t> unordered(size_t(faces), 1);
  unordered.back() = 0;  // label 1 before label 0
  for (const std::string& payload :
       {labels(faces + 1, zeros), labels(2, zeros), labels(3, skips), labels(2, unordered),
        labels(-1, zeros), labels(1 << 30, zeros)}) {
    ASSERT_TRUE(
        write_cache_entry(entry, kPlanarClustersEntry, planar_clusters_key(m.mesh, {}), payload));
    const ClusteredModel again = cluster_model(m.mesh, {}, dir);
    EXPECT_EQ(again.cache, CacheResult::kReplaced);
    EXPECT_EQ(again.face_cluster, fresh.face_cluster);
  }
  // one cluster of every face, numbered right, is a labelling the cache takes as it is
  ASSERT_TRUE(write_cache_entry(entry, kPlanarClustersEntry, planar_clusters_key(m.mesh, {}),
                                labels(1, zeros)));
  const ClusteredModel one = cluster_model(m.mesh, {}, dir);
  EXPECT_EQ(one.cache, CacheResult::kHit);
  EXPECT_EQ(one.planar_clusters, 1);
}

TEST(ClusterCache, UnwritableFolderOnlyTurnsTheCacheOff) {
  const Model m = load_model("gen:cube");
  // a file where the folder should be
  const fs::path blocker = test::write_file("not_a_folder", "x");
  const ClusteredModel c = cluster_model(m.mesh, {}, blocker / "cache");
  EXPECT_EQ(c.cache, CacheResult::kNone);
  EXPECT_EQ(c.clusters.size(), 6u);
}

}  // namespace
}  // namespace plinth

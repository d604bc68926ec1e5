// SPDX-License-Identifier: GPL-3.0-or-later
#include "engine/cluster_cache.h"

#include <algorithm>
#include <cstring>
#include <string>
#include <utility>
#include <vector>

#include "engine/cache_entry.h"

namespace plinth {
namespace {

// the hash of a mesh's positions and indices and a version
Fnv mesh_hash(const Mesh& mesh, uint32_t version) {
  Fnv f;
  f.add(version);
  const int64_t nv = mesh.V.rows(), nf = mesh.F.rows();
  f.add(nv);
  f.add(nf);
  f.add(mesh.V.data(), size_t(nv) * 3 * sizeof(double));
  f.add(mesh.F.data(), size_t(nf) * 3 * sizeof(int32_t));
  return f;
}

// a per-face labelling: label of each face in [0, count)
struct FaceLabels {
  std::vector<int32_t> label;
  int32_t count = 0;
};

// a labelling from an entry's payload (the count, then a label per face); nullopt when it is
// not one of `faces` labels within range, or counts more labels than faces, or (`by_first_face`)
// is not numbered in the order of each label's first face, as planar_clusters numbers them
std::optional<FaceLabels> parse_labels(const std::string& payload, int64_t faces,
                                       bool by_first_face) {
  if (payload.size() != 4 + size_t(faces) * 4) {
    return std::nullopt;
  }
  FaceLabels labels;
  std::memcpy(&labels.count, payload.data(), 4);
  if (labels.count < 0 || labels.count > faces) {
    return std::nullopt;
  }
  labels.label.resize(size_t(faces));
  std::memcpy(labels.label.data(), payload.data() + 4, size_t(faces) * 4);
  int32_t next = 0;
  for (int32_t id : labels.label) {
    if (id < 0 || id >= labels.count || (by_first_face && id > next)) {
      return std::nullopt;
    }
    next = std::max(next, id + 1);
  }
  if (by_first_face && next != labels.count) {
    return std::nullopt;
  }
  return labels;
}

// the labelling under `key` from `dir` when intact there, else compute() stored there
template <typename Compute>
FaceLabels cached_labels(const CacheEntryKind& kind, uint64_t key, int64_t faces,
                         bool by_first_face, const std::filesystem::path& dir, CacheResult& result,
                         Compute&& compute) {
  return cached_entry(
      kind, key, dir, result,
      [&](const std::string& payload) { return parse_labels(payload, faces, by_first_face); },
      compute,
      [](const FaceLabels& labels) {
        std::string payload(reinterpret_cast<const char*>(&labels.count), 4);
        payload.append(reinterpret_cast<const char*>(labels.label.data()), labels.label.size() * 4);
        return payload;
      });
}

}  // namespace

uint64_t planar_clusters_key(const Mesh& mesh, const PlanarClusterOptions& options) {
  Fnv f = mesh_hash(mesh, kPlanarClustersVersion);
  f.add(options.thickness);
  f.add(options.max_angle);
  return f.h;
}

PlanarClusters cached_planar_clusters(const Mesh& mesh, const PlanarClusterOptions& options,
                                      const std::filesystem::path& dir, CacheResult& result,
                                      FaceAdjacency& adjacency) {
  bool adjacency_built = false;
  FaceLabels labels = cached_labels(
      kPlanarClustersEntry, planar_clusters_key(mesh, options), mesh.F.rows(), true, dir, result,
      [&] {
        AdjacentPlanarClusters both = adjacent_planar_clusters(mesh.V, mesh.F, options);
        adjacency = std::move(both.adjacency);
        adjacency_built = true;
        return FaceLabels{std::move(both.clusters.face_cluster), both.clusters.num_clusters};
      });
  // (read from the cache: the adjacency alone)
  if (!adjacency_built) {
    adjacency = face_adjacency(mesh.F, mesh.V.rows());
  }
  PlanarClusters pc;
  pc.face_cluster = std::move(labels.label);
  pc.num_clusters = labels.count;
  return pc;
}

uint64_t convex_decomposition_key(const Mesh& mesh, const ConvexDecompositionOptions& options) {
  Fnv f = mesh_hash(mesh, kConvexDecompositionVersion);
  f.add(options.concavity);
  f.add(options.convex_tolerance);
  f.add(options.max_faces);
  return f.h;
}

ConvexDecomposition cached_convex_decomposition(const Mesh& mesh, const FaceComponents& components,
                                                const ConvexDecompositionOptions& options,
                                                const std::filesystem::path& dir,
                                                CacheResult& result) {
  FaceLabels labels = cached_labels(kConvexPiecesEntry, convex_decomposition_key(mesh, options),
                                    mesh.F.rows(), false, dir, result, [&] {
                                      ConvexDecomposition d =
                                          convex_decomposition(mesh.V, mesh.F, components, options);
                                      return FaceLabels{std::move(d.face_piece), d.num_pieces};
                                    });
  ConvexDecomposition d;
  d.face_piece = std::move(labels.label);
  d.num_pieces = labels.count;
  return d;
}

}  // namespace plinth

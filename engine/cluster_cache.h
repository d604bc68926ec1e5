// SPDX-License-Identifier: GPL-3.0-or-later
// The clustering kernel's and the convex decomposition's outputs on disk, so a sweep computes
// each once per model.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

#include "engine/cache_entry.h"
#include "engine/mesh.h"
#include "kernels/convex_decomposition.h"
#include "kernels/face_adjacency.h"
#include "kernels/planar_clusters.h"

namespace plinth {

/// Bump when planar_clusters can give other clusters for the same input: entries of another
/// version are stale and rebuilt. 2: parallel parts; 3: coplanar pre-pass; 4: planes by Newton;
/// 5: sampled part splits; 6: border merges level by level; 7: a coplanar patch's faces go to
/// its lowest face's part even when the patch breaks the bounds.
inline constexpr uint32_t kPlanarClustersVersion = 7;

/// Bump when convex_decomposition can give other pieces for the same input.
inline constexpr uint32_t kConvexDecompositionVersion = 1;

/// The cache's entries of per-face labels (a count, then a label per face): planar clusters
/// (`<key>.plc`) and convex pieces (`<key>.pld`).
inline constexpr CacheEntryKind kPlanarClustersEntry = {
    {'P', 'L', 'N', 'T', 'C', 'L', 'U', '2'}, kPlanarClustersVersion, "plc"};
inline constexpr CacheEntryKind kConvexPiecesEntry = {
    {'P', 'L', 'N', 'T', 'C', 'V', 'X', '2'}, kConvexDecompositionVersion, "pld"};

/// The cache key of a mesh and the clustering thresholds: a 64-bit hash of the repaired mesh's
/// positions and indices, the thresholds and kPlanarClustersVersion.
uint64_t planar_clusters_key(const Mesh& mesh, const PlanarClusterOptions& options);

/// Planar clusters of `mesh`, from the cache folder `dir` when an entry for its key is there and
/// intact, else computed by adjacent_planar_clusters and stored; `adjacency` gets
/// face_adjacency(mesh.F) either way (built beside the faces' planes when the clusters are
/// computed). Entries are checked (magic, version, key, sizes, checksum, id ranges) and written
/// through a temporary file and a rename, so a crash never leaves a half-written entry; a folder
/// that cannot be written only turns the cache off. `dir` empty: no cache.
PlanarClusters cached_planar_clusters(const Mesh& mesh, const PlanarClusterOptions& options,
                                      const std::filesystem::path& dir, CacheResult& result,
                                      FaceAdjacency& adjacency);

/// The cache key of a mesh and the decomposition's options (as planar_clusters_key).
uint64_t convex_decomposition_key(const Mesh& mesh, const ConvexDecompositionOptions& options);

/// Convex pieces of `mesh` (components: face_components of its dual graph), from the cache folder
/// `dir` like cached_planar_clusters (entries of their own kind, `<key>.pld`), else computed by
/// convex_decomposition and stored. `dir` empty: no cache.
ConvexDecomposition cached_convex_decomposition(const Mesh& mesh, const FaceComponents& components,
                                                const ConvexDecompositionOptions& options,
                                                const std::filesystem::path& dir,
                                                CacheResult& result);

}  // namespace plinth

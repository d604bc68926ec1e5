// SPDX-License-Identifier: GPL-3.0-or-later
// The clustering kernel's output on disk, so a sweep clusters each model once.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

#include "engine/mesh.h"
#include "kernels/face_adjacency.h"
#include "kernels/planar_clusters.h"

namespace plinth {

/// Bump when planar_clusters can give other clusters for the same input: entries of another
/// version are stale and rebuilt.
inline constexpr uint32_t kPlanarClustersVersion = 2;  // 2: parallel parts

/// What a cache lookup did.
enum class CacheResult {
  kNone,      ///< no cache in use, or it could not be written (the result is still right)
  kHit,       ///< read from the cache
  kStored,    ///< computed and stored
  kReplaced,  ///< a stale or corrupt entry was found, recomputed and replaced
};

/// "none", "hit", "stored" or "replaced".
const char* cache_result_name(CacheResult r);

/// The cache key of a mesh and the clustering thresholds: a 64-bit hash of the repaired mesh's
/// positions and indices, the thresholds and kPlanarClustersVersion.
uint64_t planar_clusters_key(const Mesh& mesh, const PlanarClusterOptions& options);

/// Planar clusters of `mesh`, from the cache folder `dir` when an entry for its key is there and
/// intact, else computed by planar_clusters (with `adjacency`, face_adjacency(mesh.F)) and stored.
/// Entries are checked (magic, version, key, sizes, checksum, id ranges) and written through a
/// temporary file and a rename, so a crash never leaves a half-written entry; a folder that cannot
/// be written only turns the cache off. `dir` empty: no cache.
PlanarClusters cached_planar_clusters(const Mesh& mesh, const FaceAdjacency& adjacency,
                                      const PlanarClusterOptions& options,
                                      const std::filesystem::path& dir, CacheResult& result);

}  // namespace plinth

// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "kernels/face_adjacency.h"
#include "kernels/mesh_types.h"

namespace plinth {

/// Bounds every planar cluster must keep.
struct PlanarClusterOptions {
  /// Largest slab: spread of a cluster's vertices along its fitted normal, metres.
  double thickness = 0.005;
  /// Largest angle between a face's normal and its cluster's fitted normal, radians.
  double max_angle = 30.0 * 3.14159265358979323846 / 180.0;
};

/// Faces grouped into planar clusters.
struct PlanarClusters {
  std::vector<int32_t> face_cluster;  ///< #F: cluster id, numbered by each cluster's lowest face
  int32_t num_clusters = 0;
  int64_t merges = 0;           ///< merges made
  int64_t coplanar_merges = 0;  ///< of them, made by the coplanar pre-pass (no queue)
  int64_t exact_checks = 0;     ///< merge tests the O(1) bounds could not decide (member scans)
  int64_t queue_pops = 0;       ///< queue entries taken (merges, refusals, re-keys, dead entries)
  int64_t fits = 0;             ///< plane fits of candidate merges (a 3x3 eigen problem each)
  int64_t refusals = 0;         ///< merges refused, after a fit, for breaking the bounds
};

/// Faces per part of the parallel clustering (see planar_clusters).
inline constexpr int64_t kFacesPerPart = 8192;

/// Parts a mesh of `num_faces` faces is clustered in: the largest power of two, at most 8, with
/// at least kFacesPerPart faces each (a function of the size only, so any thread count gives
/// the same clusters).
int planar_cluster_parts(int64_t num_faces);

/// Greedy bottom-up planar clustering over the dual graph (Garland, Willmott and Heckbert's
/// hierarchical face clustering, with hard planarity bounds).
///
/// Every face starts as a cluster carrying its area, first and second area moments and area-
/// weighted normal sum, so the plane fit of any merge (the smallest eigenvector of the merged
/// covariance, by Newton on its characteristic cubic) is O(1). Dual-graph edges wait in a
/// priority queue (a radix heap: keys only rise) keyed by a lower bound of the merged cluster's
/// cost: area-weighted squared distance to its plane over thickness², plus its normal spread
/// Σ A_f (1 - n·n_f) at the best normal; both only grow as clusters grow, so a stale entry is a
/// lower bound and is re-keyed when it surfaces rather than re-pushed after every merge (a memo
/// keeps each re-keyed pair's key and eigenvalue bound with both clusters' versions, so that a
/// pair met again before either side grows goes from that bound to its plane fit). A merge
/// is refused when the merged slab exceeds `thickness` or a face strays from the fitted normal
/// by more than `max_angle`. Both are decided in O(1) from per-cluster bounds (a slab interval
/// with a radius, a cone of face normals) where they suffice, by a scan of the members where
/// not, unless a cluster's mean face normal already strays past `max_angle` (then some face
/// surely does). Ties go to the lower face ids.
///
/// First, before any queue: neighbouring faces whose normals agree to rounding (1 - cos below
/// 1e-12) and whose vertices lie within 1e-6 x thickness of each other's plane join in coplanar
/// patches by union-find. The greedy would take these zero-cost merges first anyway; in CAD
/// models they are about half of all merges. A patch is measured exactly, and one that creeps
/// past the bounds along many faces is left as single faces to the queue.
///
/// Parallel: the faces are split into planar_cluster_parts(#F) spatially compact parts
/// (spatial_partition of their centroids; a patch goes with its lowest face); each part is
/// clustered on its own (its records, pairs and queue by one task), the parts at once on the TBB
/// pool, and the merges across the border of each subtree of the partition run once both its
/// halves are done. The result depends only on the input, never on the thread count or the
/// scheduling.
///
/// V: #V by 3 positions; F: #F by 3 indices; adj: face_adjacency(F). Faces of zero area have no
/// normal and no weight, but their vertices still count toward the slab.
PlanarClusters planar_clusters(const MatX3d& V, const MatX3i& F, const FaceAdjacency& adj,
                               const PlanarClusterOptions& options = {});

/// What planar_clusters first finds of the faces, without their adjacency: so it can be found
/// while face_adjacency runs.
struct PlanarFaces {
  MatX3d V;                             ///< the positions, about their bounding box's centre
  std::vector<Eigen::Vector3d> normal;  ///< #F unit normals (zero for a face of zero area)
  std::vector<double> area;             ///< #F areas
  std::vector<int32_t> part;            ///< #F parts: spatial_partition of the centroids
};

/// The faces' planes and parts (see PlanarFaces), in parallel.
PlanarFaces planar_faces(const MatX3d& V, const MatX3i& F);

/// planar_clusters from the faces' planes and parts (planar_faces(V, F)): the same clusters.
/// Throws std::invalid_argument when `faces` is not of #F faces.
PlanarClusters planar_clusters(PlanarFaces faces, const MatX3i& F, const FaceAdjacency& adj,
                               const PlanarClusterOptions& options = {});

/// A mesh's face adjacency and its planar clusters.
struct AdjacentPlanarClusters {
  FaceAdjacency adjacency;  ///< face_adjacency(F, #V)
  PlanarClusters clusters;  ///< planar_clusters(V, F, adjacency, options)
};

/// face_adjacency and planar_clusters of a mesh: the same results as the two calls in turn.
/// When the pool has two threads or more (parallel_threads), the adjacency runs beside
/// planar_faces, both on the pool (a thread done with one helps with the other); on one, the
/// adjacency comes first.
AdjacentPlanarClusters adjacent_planar_clusters(const MatX3d& V, const MatX3i& F,
                                                const PlanarClusterOptions& options = {});

}  // namespace plinth

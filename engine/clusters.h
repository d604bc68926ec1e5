// SPDX-License-Identifier: GPL-3.0-or-later
// Stage 2 of the pipeline: a repaired mesh in, planar clusters with the parameters of the
// paper's Definition 1 out (fitted plane, CoG, boundaries, neighbours, convexity), with the
// table-leg clusters of Definition 3 merged.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "engine/cluster_cache.h"
#include "engine/mesh.h"
#include "kernels/min_area_rectangle.h"
#include "kernels/planar_clusters.h"

namespace plinth {

/// Definition 2 of the paper.
enum class Convexity { kConvex, kConcave, kNotClassified };

/// "CONVEX", "CONCAVE" or "NOTCLASSIFIED".
const char* convexity_name(Convexity c);

/// A neighbouring cluster and the length of the boundary shared with it.
struct ClusterNeighbor {
  int32_t cluster = -1;
  double shared_length = 0;  ///< metres
};

/// One planar cluster (or a table-leg cluster of several separated parts).
struct Cluster {
  int32_t id = -1;
  std::vector<int32_t> faces;                      ///< triangles of the mesh, ascending
  double area = 0;                                 ///< m²
  Eigen::Vector3d n_M = Eigen::Vector3d::UnitZ();  ///< outward unit normal of the fitted plane
  Eigen::Vector3d p_MC = Eigen::Vector3d::Zero();  ///< area-weighted CoG projected onto the plane
  Convexity convexity = Convexity::kNotClassified;
  bool table_leg = false;                  ///< merged from separated CONVEX parts (Definition 3)
  int32_t parts = 1;                       ///< separated parts (more than 1 for table-leg clusters)
  int32_t holes = 0;                       ///< inner boundary loops
  std::vector<ClusterNeighbor> neighbors;  ///< ascending by id
  /// Definition 1's Contacting Cluster: large enough to be a contact candidate (area at least
  /// ClusterOptions::min_contact_ratio of the largest cluster's).
  bool contact = true;
  /// In-plane axes: u_M × w_M = n_M. The 2D quantities below are coordinates along them about
  /// p_MC.
  Eigen::Vector3d u_M = Eigen::Vector3d::UnitX();
  Eigen::Vector3d w_M = Eigen::Vector3d::UnitY();
  /// Convex hull of the cluster's vertices projected onto its plane, counter-clockwise; for a
  /// table-leg cluster, of all its parts (the support region).
  std::vector<Eigen::Vector2d> hull;
  /// Smallest-area rectangle around the hull.
  Rectangle2d rectangle;
};

/// Thresholds of the clustering and of the table-leg merge.
struct ClusterOptions {
  PlanarClusterOptions planar;
  /// Table legs: largest |(p_i - p_j)·n_i|, metres (the original code: 2.5 mm).
  double leg_offset = 0.0025;
  /// Table legs: largest 1 - n_i·n_j (the original code: 0.05).
  double leg_normal = 0.05;
  /// Neighbours whose normals differ by less than this angle (radians) are flat, neither
  /// convex nor concave, in the convexity test.
  double flat_angle = 1.0 * 3.14159265358979323846 / 180.0;
  /// Clusters smaller than this fraction of the largest are not contact candidates (the
  /// original code: 1/1000).
  double min_contact_ratio = 1e-3;
};

/// A mesh's clusters. Frame M is the mesh's own frame.
struct ClusteredModel {
  std::vector<Cluster> clusters;
  std::vector<int32_t> face_cluster;       ///< #F: the cluster of each triangle
  int64_t planar_clusters = 0;             ///< clusters before table legs were merged
  double time_s = 0;                       ///< adjacency, clustering and parameters, seconds
  CacheResult cache = CacheResult::kNone;  ///< where the planar clusters came from
};

/// Cluster a repaired mesh and compute every cluster's parameters.
///
/// Convexity (Definition 2): across each edge shared with a neighbouring cluster j, the lines
/// p_f + t n_i and p_g + s n_j through the two faces' centroids along the clusters' normals are
/// intersected (least squares in the plane of the normals); t, s < 0 is convex there, t, s > 0
/// concave. Each neighbour counts as convex or concave by the length-weighted majority of its
/// shared edges; neighbours within `flat_angle` of parallel count as neither. All convex:
/// CONVEX; all concave: CONCAVE; otherwise (or with no classified neighbour) NOTCLASSIFIED.
///
/// Table legs (Definition 3): CONVEX clusters i, j that are not neighbours, with
/// |(p_i - p_j)·n_i| < leg_offset and 1 - n_i·n_j < leg_normal both ways, merge (transitively).
/// Candidates come from buckets of quantised normals and plane offsets, not from all pairs.
///
/// cache_dir: a folder for cached planar clusters (see cached_planar_clusters); empty for none.
ClusteredModel cluster_model(const Mesh& mesh, const ClusterOptions& options = {},
                             const std::filesystem::path& cache_dir = {});

}  // namespace plinth

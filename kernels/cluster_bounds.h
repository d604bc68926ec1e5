// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstdint>
#include <vector>

#include "kernels/mesh_types.h"

namespace plinth {

/// The worst planarity over a set of clusters, measured afresh from the vertices.
struct ClusterBounds {
  double max_slab = 0;   ///< largest spread of a cluster's vertices along its fitted normal, m
  double max_angle = 0;  ///< largest angle between a face's normal and its cluster's, radians
  int32_t clusters = 0;
};

/// Measure any face -> cluster map (plinth's, or another method's): each cluster's plane is fitted
/// by area-weighted PCA (its normal the covariance's smallest eigenvector, turned to agree with
/// the faces), then its vertices' spread along that normal and its faces' largest angle to it.
///
/// V: #V by 3; F: #F by 3; face_cluster: #F non-negative cluster ids.
ClusterBounds measure_cluster_bounds(const MatX3d& V, const MatX3i& F,
                                     const std::vector<int32_t>& face_cluster);

}  // namespace plinth

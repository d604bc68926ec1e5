// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <span>

#include "kernels/mesh_types.h"

namespace plinth {

/// The plane best fitting a set of triangles.
struct PlaneFit {
  double area = 0;                                     ///< total area, m²
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();   ///< unit, agreeing with the faces' winding
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();  ///< area-weighted centroid (on the plane)
};

/// Area-weighted least-squares plane of the triangles `faces` of (V, F): its normal is the
/// smallest eigenvector of the surface's covariance (exact area moments of each triangle),
/// turned to agree with the area-weighted face normals. Zero total area gives the faces' mean
/// normal (or +z) through the first vertex.
PlaneFit fit_plane(const MatX3d& V, const MatX3i& F, std::span<const int32_t> faces);

}  // namespace plinth

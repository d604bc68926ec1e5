// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <vector>

#include "kernels/mesh_types.h"

namespace plinth {

/// A plane by a point and an orthonormal frame: u × w = n.
struct PlaneFrame {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  Eigen::Vector3d u = Eigen::Vector3d::UnitX();
  Eigen::Vector3d w = Eigen::Vector3d::UnitY();
  Eigen::Vector3d n = Eigen::Vector3d::UnitZ();
};

/// A sample of a surface patch: in-plane coordinates (along u and w about the origin) and the
/// surface's offset from the plane along n there.
struct SurfaceSample {
  Eigen::Vector2d uw = Eigen::Vector2d::Zero();
  double offset = 0;
};

/// Samples of a set of faces (a planar cluster) for the inclusion and support tests: the
/// vertices on its boundary (edges used by one listed face only), at most `max_boundary` of
/// them evenly strided, pulled towards the plane origin by `inset` metres so that rays cast at
/// them land inside the patch; and the points of a square grid of spacing `spacing` (aligned with
/// u and w at the origin) that fall inside some face's projection, with that face's offset
/// there. Faces standing edge-on to the plane are skipped for the grid.
std::vector<SurfaceSample> cluster_samples(const MatX3d& V, const MatX3i& F,
                                           std::span<const int32_t> faces, const PlaneFrame& plane,
                                           double spacing, size_t max_boundary,
                                           double inset = 1e-6);

}  // namespace plinth

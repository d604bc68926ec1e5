// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "kernels/mesh_types.h"

namespace plinth {

/// Convex hull of 3D points by incremental insertion: the hull's triangles as indices into the
/// rows of P (#P by 3), wound counter-clockwise seen from outside. Points within a relative
/// 1e-9 of the bounding-box diagonal of a face's plane count as on it (coplanar hull regions
/// come out as several triangles of one plane). Fewer than four points not on one plane give no
/// triangles.
MatX3i convex_hull_3d(const MatX3d& P);

/// A planar facet of a convex hull: hull triangles whose planes agree, merged.
struct HullFacet {
  Eigen::Vector3d n = Eigen::Vector3d::UnitZ();        ///< outward unit normal
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();  ///< area-weighted
  double area = 0;
  std::vector<int32_t> triangles;  ///< rows of the hull's triangle list
  std::vector<int32_t> vertices;   ///< rows of P on the facet, ascending
};

/// The hull's triangles (from convex_hull_3d) grouped into planar facets: neighbours across an
/// edge merge when their normals differ by less than max_angle radians.
std::vector<HullFacet> hull_facets(const MatX3d& P, const MatX3i& hull, double max_angle = 1e-3);

}  // namespace plinth

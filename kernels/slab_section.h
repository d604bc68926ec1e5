// SPDX-License-Identifier: GPL-3.0-or-later
// The part of a triangle mesh within a slab about a plane, seen along the plane's normal: the
// region where anything resting on that plane can touch the mesh.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <vector>

#include "kernels/cluster_samples.h"
#include "kernels/mesh_types.h"

namespace plinth {

/// The heights over `plane` (along n) of the #V by 3 positions V.
std::vector<double> plane_heights(const MatX3d& V, const PlaneFrame& plane);

/// Row v of V in `plane`'s coordinates (along u and w about its origin).
inline Eigen::Vector2d plane_coordinates(const MatX3d& V, Eigen::Index v, const PlaneFrame& plane) {
  const Eigen::Vector3d d = V.row(v).transpose() - plane.origin;
  return Eigen::Vector2d(d.dot(plane.u), d.dot(plane.w));
}

/// The corners, in `plane`'s coordinates (along u and w about its origin), of the pieces of the
/// #V by 3 positions V and #F by 3 triangles F that lie within `half_width` of the plane (along
/// n): the vertices inside the slab and the points where edges cross its two faces. Their
/// convex hull holds the projection of every surface point in the slab. Unordered, possibly
/// repeated; empty when no triangle reaches the slab.
std::vector<Eigen::Vector2d> slab_section_points(const MatX3d& V, const MatX3i& F,
                                                 const PlaneFrame& plane, double half_width);

/// The same for the triangles of F indexed by `faces` only (each listed once), appended to
/// `out`: the section of a chosen part of the mesh.
void slab_section_points(const MatX3d& V, const MatX3i& F, std::span<const int32_t> faces,
                         const PlaneFrame& plane, double half_width,
                         std::vector<Eigen::Vector2d>& out);

}  // namespace plinth

// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <Eigen/Core>

#include "kernels/mesh_types.h"

namespace plinth {

/// Surface and volume integrals of a triangle mesh.
struct MeshIntegrals {
  double area = 0.0;                 ///< total triangle area, m²
  Eigen::Vector3d surface_centroid;  ///< area-weighted centroid of the surface
  double signed_volume = 0.0;        ///< divergence-theorem volume; meaningful when closed
  Eigen::Vector3d volume_centroid;   ///< centroid of the enclosed solid; meaningful when closed
};

/// Area, surface centroid, signed volume and volume centroid of a triangle mesh.
///
/// The volume terms treat the mesh as a closed, outward-wound surface (each triangle spans a
/// tetrahedron with a reference point at the bounding-box centre, which keeps the sums well
/// conditioned far from the origin); on open meshes they are not a volume.
///
/// V: #V by 3 positions; F: #F by 3 indices.
MeshIntegrals mesh_integrals(const MatX3d& V, const MatX3i& F);

/// Area of each triangle: #F values, m².
Eigen::VectorXd triangle_areas(const MatX3d& V, const MatX3i& F);

}  // namespace plinth

// SPDX-License-Identifier: GPL-3.0-or-later
// Collision and distance between posed triangle meshes (FCL's OBBRSS bounding-volume trees),
// behind an interface free of FCL's headers: FCL is costly to compile, so this is its only file.
#pragma once

#include <Eigen/Geometry>
#include <memory>
#include <span>

#include "kernels/mesh_types.h"

namespace plinth {

/// A triangle mesh's bounding-volume tree, built once; queries may run from many threads.
class CollisionMesh {
 public:
  /// The tree of all faces of F (#F by 3) over V (#V by 3).
  CollisionMesh(const MatX3d& V, const MatX3i& F);
  /// The tree of the faces listed in `faces` only (indices into F).
  CollisionMesh(const MatX3d& V, const MatX3i& F, std::span<const int32_t> faces);
  ~CollisionMesh();
  CollisionMesh(const CollisionMesh&) = delete;
  CollisionMesh& operator=(const CollisionMesh&) = delete;

  /// Triangles in the tree (0: an empty mesh, which collides with nothing).
  int64_t triangles() const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
  friend bool meshes_collide(const CollisionMesh&, const Eigen::Isometry3d&, const CollisionMesh&,
                             const Eigen::Isometry3d&);
  friend double mesh_distance(const CollisionMesh&, const Eigen::Isometry3d&, const CollisionMesh&,
                              const Eigen::Isometry3d&);
};

/// Whether the surfaces of mesh a posed at X_WA and mesh b posed at X_WB intersect (surfaces
/// only: a mesh wholly inside the other's solid does not collide).
bool meshes_collide(const CollisionMesh& a, const Eigen::Isometry3d& X_WA, const CollisionMesh& b,
                    const Eigen::Isometry3d& X_WB);

/// The smallest distance between the two posed surfaces, metres, within 2% or 0.5 mm (which
/// lets the search prune); 0 when they intersect, infinity when either is empty.
double mesh_distance(const CollisionMesh& a, const Eigen::Isometry3d& X_WA, const CollisionMesh& b,
                     const Eigen::Isometry3d& X_WB);

}  // namespace plinth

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
  /// Marks a tree of a convex hull (see the constructor below).
  struct ConvexHull {};
  /// The tree of H (#H by 3), the convex hull of V's points wound outward (convex_hull_3d), kept
  /// with the hull's planes so that distance queries can bound through it
  /// (mesh_distance_via_hull).
  CollisionMesh(const MatX3d& V, const MatX3i& H, ConvexHull);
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
  friend bool meshes_collide_via_hull(const CollisionMesh&, const CollisionMesh&,
                                      const Eigen::Isometry3d&, const CollisionMesh&,
                                      const Eigen::Isometry3d&);
  friend double mesh_distance_via_hull(const CollisionMesh&, const CollisionMesh&,
                                       const Eigen::Isometry3d&, const CollisionMesh&,
                                       const Eigen::Isometry3d&);
};

/// Whether the surfaces of mesh a posed at X_WA and mesh b posed at X_WB intersect (surfaces
/// only: a mesh wholly inside the other's solid does not collide).
bool meshes_collide(const CollisionMesh& a, const Eigen::Isometry3d& X_WA, const CollisionMesh& b,
                    const Eigen::Isometry3d& X_WB);

/// meshes_collide, answered sooner through `a_hull` (as for mesh_distance_via_hull): when b
/// meets neither the hull's surface nor its solid (no piece of b inside), it cannot meet a,
/// which lies within; else the full test. The hull's tree is small, and its surface stays clear
/// of a support the object only nearly touches, where a's own many triangles would each be
/// tested. (A hull of more than a quarter of a's triangles, as a convex object's is, is not asked.)
bool meshes_collide_via_hull(const CollisionMesh& a, const CollisionMesh& a_hull,
                             const Eigen::Isometry3d& X_WA, const CollisionMesh& b,
                             const Eigen::Isometry3d& X_WB);

/// The smallest distance between the two posed surfaces, metres, within 2% or 0.5 mm (which
/// lets the search prune); 0 when they intersect, infinity when either is empty.
double mesh_distance(const CollisionMesh& a, const Eigen::Isometry3d& X_WA, const CollisionMesh& b,
                     const Eigen::Isometry3d& X_WB);

/// mesh_distance within the same tolerance, found sooner through `a_hull`: the tree of the
/// convex hull of a's vertices over the same vertex array (the ConvexHull constructor; each
/// hull corner is then a vertex of a, and each of a's vertices must lie on one of its
/// triangles, as in a repaired mesh).
///
/// The hull's tree is small and quick to query. Its triangle nearest b has three corners on a,
/// whose distance U to b's nearest triangle is an actual distance between the two surfaces: an
/// upper bound. When no piece of b (triangles joined at shared vertices) lies inside the hull,
/// the hull's distance is a lower bound (a, inside its hull, is no nearer to anything outside);
/// U within the tolerance of it is the answer. Otherwise the full query runs, pruning against U
/// from its start. The bounds only save work: b reaching into a concavity of a costs time,
/// never accuracy.
double mesh_distance_via_hull(const CollisionMesh& a, const CollisionMesh& a_hull,
                              const Eigen::Isometry3d& X_WA, const CollisionMesh& b,
                              const Eigen::Isometry3d& X_WB);

}  // namespace plinth

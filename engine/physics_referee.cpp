// SPDX-License-Identifier: GPL-3.0-or-later
#include "engine/physics_referee.h"

#include <Eigen/Geometry>

#include "engine/cluster_cache.h"
#include "kernels/face_adjacency.h"
#include "kernels/face_components.h"

namespace plinth {

std::vector<MatX3d> convex_pieces(const Mesh& mesh, const ConvexDecompositionOptions& options,
                                  const std::filesystem::path& cache_dir) {
  const FaceComponents components =
      face_components(face_adjacency(mesh.F, mesh.V.rows()), mesh.F.rows());
  CacheResult cache = CacheResult::kNone;
  const ConvexDecomposition d =
      cached_convex_decomposition(mesh, components, options, cache_dir, cache);
  return piece_points(mesh.V, mesh.F, d);
}

RefereeVerdict referee(const std::vector<MatX3d>& object_pieces, const Eigen::Vector3d& p_OG,
                       const std::vector<MatX3d>& env_pieces, const Placement& placement,
                       const RefereeOptions& options) {
  // the environment's pieces near the object: it cannot reach farther ones without moving
  // more than max_moved
  Eigen::AlignedBox3d box_W;
  for (const MatX3d& piece : object_pieces) {
    for (Eigen::Index k = 0; k < piece.rows(); ++k) {
      box_W.extend(placement.X_WO * Eigen::Vector3d(piece.row(k).transpose()));
    }
  }
  const double reach = options.max_moved + options.near_margin;
  box_W.min().array() -= reach;
  box_W.max().array() += reach;
  std::vector<MatX3d> near;
  for (const MatX3d& piece : env_pieces) {
    Eigen::AlignedBox3d piece_box(piece.colwise().minCoeff().transpose(),
                                  piece.colwise().maxCoeff().transpose());
    if (piece.rows() > 0 && box_W.intersects(piece_box)) {
      near.push_back(piece);
    }
  }
  const DropResult drop = rigid_drop(object_pieces, p_OG, near, placement.X_WO, options.drop);
  RefereeVerdict v;
  if (drop.initial_penetration > options.max_initial_penetration) {
    v.judged = false;
    return v;
  }
  v.moved = drop.moved;
  v.turned = drop.turned;
  v.stays = drop.moved < options.max_moved && drop.turned < options.max_turned;
  return v;
}

}  // namespace plinth

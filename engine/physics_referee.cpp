// SPDX-License-Identifier: GPL-3.0-or-later
#include "engine/physics_referee.h"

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
  const DropResult drop = rigid_drop(object_pieces, p_OG, env_pieces, placement.X_WO, options.drop);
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

// SPDX-License-Identifier: GPL-3.0-or-later
#include "engine/physics_referee.h"

#include "kernels/face_adjacency.h"
#include "kernels/face_components.h"

namespace plinth {

std::vector<MatX3d> convex_pieces(const Mesh& mesh) {
  // the vertices of each connected component
  const FaceComponents components =
      face_components(face_adjacency(mesh.F, mesh.V.rows()), mesh.F.rows());
  std::vector<int32_t> vertex_component(size_t(mesh.V.rows()), -1);
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
    for (int k = 0; k < 3; ++k) {
      vertex_component[size_t(mesh.F(f, k))] = components.component[size_t(f)];
    }
  }
  std::vector<std::vector<int32_t>> members(size_t(components.count));
  for (size_t v = 0; v < vertex_component.size(); ++v) {
    if (vertex_component[v] >= 0) {
      members[size_t(vertex_component[v])].push_back(int32_t(v));
    }
  }
  std::vector<MatX3d> pieces;
  for (const std::vector<int32_t>& m : members) {
    MatX3d P(Eigen::Index(m.size()), 3);
    for (size_t k = 0; k < m.size(); ++k) {
      P.row(Eigen::Index(k)) = mesh.V.row(m[k]);
    }
    pieces.push_back(std::move(P));
  }
  return pieces;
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

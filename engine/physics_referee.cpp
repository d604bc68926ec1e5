// SPDX-License-Identifier: GPL-3.0-or-later
#include "engine/physics_referee.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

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
  std::vector<MatX3d> pieces = piece_points(mesh.V, mesh.F, d);

  // a flat piece (an open sheet, a single board face) has no inside for Bullet to push out of:
  // objects fall through it; it gets a back, kFlatThickness behind its faces
  constexpr double kFlatThickness = 0.001;
  std::vector<Eigen::Vector3d> normal(pieces.size(), Eigen::Vector3d::Zero());
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
    const Eigen::Vector3d a = mesh.V.row(mesh.F(f, 0)), b = mesh.V.row(mesh.F(f, 1)),
                          c = mesh.V.row(mesh.F(f, 2));
    normal[size_t(d.face_piece[size_t(f)])] += (b - a).cross(c - a);
  }
  for (size_t k = 0; k < pieces.size(); ++k) {
    MatX3d& P = pieces[k];
    if (P.rows() == 0 || !(normal[k].norm() > 0)) {
      continue;
    }
    const Eigen::Vector3d n = normal[k].normalized();
    const double offset = n.dot(P.row(0).transpose());
    double thickness = 0;
    for (Eigen::Index i = 0; i < P.rows(); ++i) {
      thickness = std::max(thickness, std::abs(n.dot(P.row(i).transpose()) - offset));
    }
    if (thickness < 1e-4) {
      MatX3d thick(2 * P.rows(), 3);
      thick << P, (P.rowwise() - kFlatThickness * n.transpose());
      P = std::move(thick);
    }
  }
  return pieces;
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

// SPDX-License-Identifier: GPL-3.0-or-later
// Placements judged by physics: each dropped in Bullet (kernels/rigid_drop) and kept if it
// stays within 10 mm and 10 degrees over 2 s.
#pragma once

#include <filesystem>
#include <vector>

#include "engine/placement.h"
#include "kernels/convex_decomposition.h"
#include "kernels/rigid_drop.h"

namespace plinth {

/// What the referee decided for one placement.
struct RefereeVerdict {
  /// false when the referee cannot judge: the object starts overlapping one of the
  /// environment's pieces (a piece's hull standing off the concave surface it covers)
  bool judged = true;
  bool stays = false;
  double moved = 0;   ///< metres
  double turned = 0;  ///< radians
};

/// Thresholds of the referee.
struct RefereeOptions {
  DropOptions drop;
  double max_moved = 0.010;                           ///< metres
  double max_turned = 10.0 * 3.14159265358979 / 180;  ///< radians
  /// Not judged when the object starts deeper than this in an environment piece, metres.
  double max_initial_penetration = 0.002;
  /// Only the environment's pieces within max_moved plus this of the object's starting box are
  /// simulated (the object cannot touch the others without failing), metres.
  double near_margin = 0.05;
};

/// The convex pieces the referee simulates a model with (point sets, their hulls used): each
/// convex connected component whole, each concave one split by HACD to within
/// options.concavity (kernels/convex_decomposition), cached in cache_dir when given (HACD takes
/// seconds on a 16k-triangle scan). A flat piece (an open sheet) gets a back 1 mm behind its
/// faces, so that Bullet has an inside to push an object out of.
std::vector<MatX3d> convex_pieces(const Mesh& mesh, const ConvexDecompositionOptions& options = {},
                                  const std::filesystem::path& cache_dir = {});

/// Drop `placement` of `object` on `env` and judge it (gravity from options.drop, in W); not
/// judged when the object starts overlapping an environment piece by more than
/// max_initial_penetration (Bullet's contacts before the first step): that piece's hull is not
/// the concave part it stands for.
RefereeVerdict referee(const std::vector<MatX3d>& object_pieces, const Eigen::Vector3d& p_OG,
                       const std::vector<MatX3d>& env_pieces, const Placement& placement,
                       const RefereeOptions& options = {});

}  // namespace plinth

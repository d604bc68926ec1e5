// SPDX-License-Identifier: GPL-3.0-or-later
// Placements judged by physics: each dropped in Bullet (kernels/rigid_drop) and kept if it
// stays within 10 mm and 10 degrees over 2 s.
#pragma once

#include <vector>

#include "engine/placement.h"
#include "kernels/rigid_drop.h"

namespace plinth {

/// What the referee decided for one placement.
struct RefereeVerdict {
  /// false when the referee cannot judge: the object starts overlapping one of the
  /// environment's hulls (a concave part, such as a room's walls, whose hull is not the part)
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
};

/// The convex pieces the referee simulates a model with: one convex hull per connected
/// component (its vertex set). Exact for convex components; for a resting object, its hull
/// touches a support where it does; a concave support (a shelf, a table with its legs) is only
/// approximated (convex decomposition is the next step).
std::vector<MatX3d> convex_pieces(const Mesh& mesh);

/// Drop `placement` of `object` on `env` and judge it (gravity from options.drop, in W); not
/// judged when the object starts overlapping an environment piece by more than
/// max_initial_penetration (Bullet's contacts before the first step): that piece's hull is not
/// the concave part it stands for.
RefereeVerdict referee(const std::vector<MatX3d>& object_pieces, const Eigen::Vector3d& p_OG,
                       const std::vector<MatX3d>& env_pieces, const Placement& placement,
                       const RefereeOptions& options = {});

}  // namespace plinth

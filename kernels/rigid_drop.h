// SPDX-License-Identifier: GPL-3.0-or-later
// The physics referee: a rigid object let go at a pose on a static environment, simulated with
// Bullet, to check that a placement stays put. Both sides are convex pieces (Bullet judges
// resting contact soundly only between convex shapes with polyhedral contact clipping).
#pragma once

#include <Eigen/Geometry>
#include <vector>

#include "kernels/mesh_types.h"

namespace plinth {

/// How the drop is simulated (defaults: the settings measured to be a sound referee).
struct DropOptions {
  double seconds = 2.0;
  double time_step = 1.0 / 240.0;
  double friction = 1.0;
  Eigen::Vector3d gravity_W = Eigen::Vector3d(0, 0, -9.81);  ///< m/s²
  double margin = 1e-4;  ///< Bullet's collision margin, metres (its default 4 cm is added outward)
};

/// Where the object ended up.
struct DropResult {
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();  ///< the object's frame at the end
  double moved = 0;   ///< distance its centre of mass travelled, metres
  double turned = 0;  ///< angle it turned through, radians
  /// The deepest overlap between the object and the environment's pieces at the start, metres:
  /// more than a hair means a piece is not the part it stands for (a hull over a concave part)
  /// and the drop says nothing.
  double initial_penetration = 0;
};

/// Let an object go at X_WO and simulate it for options.seconds. object_pieces: convex pieces
/// of the object (each a point set, #P by 3, in its frame O; their hulls are used); p_OG: its
/// centre of mass in O. env_pieces: static convex pieces of the environment in W. Sleeping is
/// off, so a slow creep is not frozen.
DropResult rigid_drop(const std::vector<MatX3d>& object_pieces, const Eigen::Vector3d& p_OG,
                      const std::vector<MatX3d>& env_pieces, const Eigen::Isometry3d& X_WO,
                      const DropOptions& options = {});

}  // namespace plinth

// SPDX-License-Identifier: GPL-3.0-or-later
// How well a reachability map answers for exact IK: both asked about the same random hand poses.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "kernels/arm_kinematics.h"
#include "kernels/reach_map.h"

namespace plinth {

/// The hand poses the check asks about, in the arm's base frame: the even ones the poses of
/// joint values drawn uniformly within the limits (reachable), the odd ones drawn uniformly in
/// the ball of the arm's reach bound with uniformly drawn rotations (mostly not). Seeded: the
/// same poses on every machine.
std::vector<Eigen::Isometry3d> reach_check_poses(const ArmKinematics& arm, int n, uint64_t seed);

/// What the map and exact IK said.
struct ReachMapCheck {
  int poses = 0;
  int agree = 0;
  int map_only = 0;   ///< reachable by the map, not by IK (the map over-approximates)
  int ik_only = 0;    ///< reachable by IK, not by the map (bins sampling never reached)
  int reachable = 0;  ///< by IK
  std::vector<int> disagreements;    ///< indices into the poses
  std::vector<Eigen::Isometry3d> X;  ///< the poses asked about (X_BT)
};

/// Ask `map` and ArmKinematics::inverse (from the middle of the joint ranges, `ik`) about
/// reach_check_poses(arm, n, seed); IK runs on the TBB pool.
ReachMapCheck check_reach_map(const ReachMap& map, const ArmKinematics& arm, int n, uint64_t seed,
                              const IkOptions& ik = {});

}  // namespace plinth

// SPDX-License-Identifier: GPL-3.0-or-later
// The reach test of the placement search: can the arm hold the object there, and above it?
#pragma once

#include <Eigen/Geometry>
#include <memory>
#include <optional>

#include "engine/model.h"
#include "kernels/arm_kinematics.h"
#include "kernels/reach_map.h"

namespace plinth {

/// The robot a placement must be reachable by.
struct ReachOptions {
  std::shared_ptr<const ArmKinematics> arm;                ///< base frame B to tool frame T
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();  ///< the arm's base in W
  /// The tool's pose in the object's frame while it holds it (the grasp); unset: top_grasp.
  std::optional<Eigen::Isometry3d> X_OT;
  /// The pre-place pose: the placement lifted this far against gravity, metres.
  double preplace_lift = 0.10;
  IkOptions ik;
  /// The arm's reachability map (in B), when set: the search's reach test answers from it, and
  /// exact IK confirms only the candidates that pass every other test (the ones reported).
  std::shared_ptr<const ReachMap> map;
};

/// A grasp from above: the tool over the object's CoG at the top of its bounding box (in O),
/// its z axis pointing down into the object (-z of O).
Eigen::Isometry3d top_grasp(const Model& object);

/// What the reach test found.
struct ReachResult {
  bool reachable = false;
  Eigen::VectorXd q;      ///< joints holding the object at the placement
  Eigen::VectorXd q_pre;  ///< and at the pre-place pose, solved from q
};

/// Whether the arm can hold the object at X_WO with the grasp X_OT, and at X_WO lifted by
/// options.preplace_lift against gravity_W (solved from the first solution, so the two are
/// one arm configuration family).
ReachResult reach(const ReachOptions& options, const Eigen::Isometry3d& X_OT,
                  const Eigen::Isometry3d& X_WO, const Eigen::Vector3d& gravity_W);

/// Whether options.map holds the hand at X_WO with the grasp X_OT and at the pre-place pose
/// (as reach(), by two bit lookups); false without a map.
bool map_reaches(const ReachOptions& options, const Eigen::Isometry3d& X_OT,
                 const Eigen::Isometry3d& X_WO, const Eigen::Vector3d& gravity_W);

}  // namespace plinth

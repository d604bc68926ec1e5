// SPDX-License-Identifier: GPL-3.0-or-later
// A serial arm as plain data, and its forward kinematics without a solver library: what the
// reachability map samples a billion times (KDL's forward solver, set up per call, takes 1.6
// times as long: bench/reach_bench).
#pragma once

#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace plinth {

/// One joint of a serial chain: the fixed transform from the previous link's frame to the
/// joint's frame, then a turn (revolute) or slide (prismatic) along `axis` in that frame; a fixed
/// joint moves nothing.
struct ArmJoint {
  enum class Type { kRevolute, kPrismatic, kFixed };
  std::string name;
  Type type = Type::kFixed;
  Eigen::Isometry3d X_PJ = Eigen::Isometry3d::Identity();  ///< previous link P to joint frame J
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();         ///< unit, in J
  double lower = 0, upper = 0;  ///< limits, radians or metres (moving joints only)
};

/// A serial chain from a base frame B to a tool frame T: joints in order from the base.
struct ArmChain {
  std::vector<ArmJoint> joints;
  /// Number of moving joints.
  int dof() const;
};

/// The tool's pose X_BT at joint values q[0 .. chain.dof()) (moving joints in chain order).
Eigen::Isometry3d chain_forward(const ArmChain& chain, const double* q);

/// An upper bound of the tool's distance from the base origin at any joint values (the sum of
/// the joints' offsets and prismatic travels), metres.
double chain_reach_bound(const ArmChain& chain);

/// Whether the chain's last moving joint turns the tool about its own z axis through a whole
/// turn: a revolute joint of range 2 pi or more whose axis line, seen from T, is T's z axis.
/// Then the hand's roll about its approach axis is free wherever the rest of the pose is
/// reachable.
bool chain_rolls_freely(const ArmChain& chain);

/// Where along the tool's z axis the last moving joint's frame sits, as a distance behind the
/// tool origin (along -z of T), when chain_rolls_freely; else 0.
double chain_wrist_offset(const ArmChain& chain);

}  // namespace plinth

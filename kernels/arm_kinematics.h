// SPDX-License-Identifier: GPL-3.0-or-later
// Forward and inverse kinematics of a serial arm with orocos KDL (this file is KDL's only
// translation unit). The arm comes in as plain data (engine/robot reads it from a URDF).
#pragma once

#include <Eigen/Geometry>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "kernels/arm_chain.h"

namespace plinth {

/// What an IK query tries.
struct IkOptions {
  int seeds = 16;                    ///< starts: the given seed, then fixed pseudo-random ones
  int max_iterations = 200;          ///< per start
  double position_tolerance = 1e-4;  ///< metres
  double angle_tolerance = 1e-3;     ///< radians
};

/// Kinematics of one chain. Queries are const and safe on many threads (each builds its own
/// solver).
class ArmKinematics {
 public:
  /// Throws std::invalid_argument when a moving joint's limits are empty (lower > upper) or its
  /// axis is zero.
  explicit ArmKinematics(ArmChain chain);
  ~ArmKinematics();
  ArmKinematics(ArmKinematics&&) noexcept;

  const ArmChain& chain() const { return chain_; }
  int dof() const { return dof_; }
  const Eigen::VectorXd& lower() const { return lower_; }
  const Eigen::VectorXd& upper() const { return upper_; }

  /// An upper bound of the tool's distance from the base origin at any joint values (the sum
  /// of the joints' offsets and prismatic travels), metres: farther poses are out of reach.
  double reach_bound() const { return reach_bound_; }

  /// The tool's pose in the base frame at joint values q (dof() entries).
  Eigen::Isometry3d forward(const Eigen::VectorXd& q) const;

  /// Joint values within the limits that put the tool at X_BT (within the options' tolerances),
  /// from `seed` first, then from further starts; nullopt when none converges (at once beyond
  /// reach_bound()).
  std::optional<Eigen::VectorXd> inverse(const Eigen::Isometry3d& X_BT, const Eigen::VectorXd& seed,
                                         const IkOptions& options = {}) const;

 private:
  struct Kdl;
  ArmChain chain_;
  int dof_ = 0;
  Eigen::VectorXd lower_, upper_;
  double reach_bound_ = 0;
  std::unique_ptr<Kdl> kdl_;
};

}  // namespace plinth

// SPDX-License-Identifier: GPL-3.0-or-later
// The reach test's robot from what a user writes (command-line options or a sweep spec): the
// URDF and its links, the base pose, the grasp, the pre-place lift and the reachability map.
#pragma once

#include <Eigen/Geometry>
#include <filesystem>
#include <string>
#include <vector>

#include "engine/reach.h"

namespace plinth {

/// A robot as a user describes it.
struct RobotSetup {
  std::string urdf;
  std::string base_link = "base_link", tool_link = "tool0";
  std::vector<double> base;   ///< X,Y,Z[,YAW] of the base in W (metres, degrees); empty: W
  std::vector<double> grasp;  ///< X,Y,Z,ROLL,PITCH,YAW of the tool in O; empty: top_grasp
  double preplace_lift = 0.10;
  /// "" (exact IK only), "auto" (the default map, kept in the cache folder) or a map file.
  std::string reach_map;
  /// What errors call the base and the grasp (the option or key that gave them).
  std::string base_name = "the robot's base", grasp_name = "the grasp";
};

/// A pose from 3 (position), 4 (and a yaw) or 6 (and roll, pitch, yaw: R = Rz Ry Rx) numbers,
/// metres and degrees; `allowed` lists the counts accepted. Throws std::invalid_argument naming
/// `what` otherwise.
Eigen::Isometry3d pose_from_numbers(const std::vector<double>& numbers,
                                    const std::vector<size_t>& allowed, const std::string& what);

/// The reach options of `robot`: its chain read from the URDF, the base and the grasp, and the
/// map read or built (cached in cache_dir). Throws InputError naming the file for a bad URDF or
/// map, std::invalid_argument naming the value for a bad base or grasp.
ReachOptions reach_options(const RobotSetup& robot, const std::filesystem::path& cache_dir);

}  // namespace plinth

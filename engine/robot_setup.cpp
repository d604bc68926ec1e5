// SPDX-License-Identifier: GPL-3.0-or-later
#include "engine/robot_setup.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "engine/reach_map_file.h"
#include "engine/robot.h"

namespace plinth {

Eigen::Isometry3d pose_from_numbers(const std::vector<double>& numbers,
                                    const std::vector<size_t>& allowed, const std::string& what) {
  // the count must be one of those allowed, every number finite
  const bool counted = std::find(allowed.begin(), allowed.end(), numbers.size()) != allowed.end();
  if (!counted ||
      !std::all_of(numbers.begin(), numbers.end(), [](double v) { return std::isfinite(v); })) {
    std::string counts;
    for (size_t k = 0; k < allowed.size(); ++k) {
      counts += (k == 0                    ? ""
                 : k + 1 == allowed.size() ? " or "
                                           : ", ") +
                std::to_string(allowed[k]);
    }
    throw std::invalid_argument(what + " takes " + counts + " finite numbers (X,Y,Z[,YAW] or " +
                                "X,Y,Z,ROLL,PITCH,YAW): " + std::to_string(numbers.size()) +
                                " given");
  }
  // position, then yaw or roll-pitch-yaw in degrees
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(numbers[0], numbers[1], numbers[2]);
  const double deg = M_PI / 180;
  if (numbers.size() == 4) {
    X.linear() = Eigen::AngleAxisd(numbers[3] * deg, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  } else if (numbers.size() == 6) {
    X.linear() = (Eigen::AngleAxisd(numbers[5] * deg, Eigen::Vector3d::UnitZ()) *
                  Eigen::AngleAxisd(numbers[4] * deg, Eigen::Vector3d::UnitY()) *
                  Eigen::AngleAxisd(numbers[3] * deg, Eigen::Vector3d::UnitX()))
                     .toRotationMatrix();
  }
  return X;
}

ReachOptions reach_options(const RobotSetup& robot, const std::filesystem::path& cache_dir) {
  ReachOptions r;
  r.arm = std::make_shared<const ArmKinematics>(
      read_arm_chain(robot.urdf, robot.base_link, robot.tool_link));
  // the base and the grasp
  if (!robot.base.empty()) {
    r.X_WB = pose_from_numbers(robot.base, {3, 4}, robot.base_name);
  }
  if (!robot.grasp.empty()) {
    r.X_OT = pose_from_numbers(robot.grasp, {6}, robot.grasp_name);
  }
  if (!(robot.preplace_lift >= 0) || !std::isfinite(robot.preplace_lift)) {
    throw std::invalid_argument("the pre-place lift must be a finite number of metres from 0");
  }
  r.preplace_lift = robot.preplace_lift;
  // the reachability map: a file of the user's, or the default map from the cache
  if (!robot.reach_map.empty()) {
    const ReachMapSource source{robot.urdf, robot.base_link, robot.tool_link, {}};
    if (robot.reach_map == "auto") {
      CacheResult got;
      r.map = std::make_shared<const ReachMap>(cached_reach_map(source, cache_dir, got));
    } else {
      r.map = std::make_shared<const ReachMap>(read_reach_map(robot.reach_map, &source));
    }
  }
  return r;
}

}  // namespace plinth

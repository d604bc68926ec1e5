// SPDX-License-Identifier: GPL-3.0-or-later
#include "engine/reach_map_check.h"

#include <random>

#include "kernels/parallel_for.h"

namespace plinth {

std::vector<Eigen::Isometry3d> reach_check_poses(const ArmKinematics& arm, int n, uint64_t seed) {
  std::vector<Eigen::Isometry3d> poses;
  poses.reserve(size_t(std::max(n, 0)));
  std::mt19937_64 rng(seed);
  const auto uniform = [&] { return double(rng() >> 11) * 0x1.0p-53; };
  const auto gaussian = [&] {
    // Box-Muller on this generator's own uniforms (std's distributions differ between libraries)
    const double u = 1.0 - uniform(), v = uniform();
    return std::sqrt(-2 * std::log(u)) * std::cos(2 * M_PI * v);
  };
  while (int(poses.size()) < n) {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    if (poses.size() % 2 == 0) {
      // the pose of joint values within the limits
      Eigen::VectorXd q(arm.dof());
      for (int k = 0; k < arm.dof(); ++k) {
        q(k) = arm.lower()(k) + uniform() * (arm.upper()(k) - arm.lower()(k));
      }
      X = chain_forward(arm.chain(), q.data());
    } else {
      // a point in the ball of the reach bound, a rotation from a normalized 4D Gaussian
      const Eigen::Vector3d p(2 * uniform() - 1, 2 * uniform() - 1, 2 * uniform() - 1);
      if (p.norm() > 1) {
        continue;
      }
      X.translation() = arm.reach_bound() * p;
      X.linear() = Eigen::Quaterniond(gaussian(), gaussian(), gaussian(), gaussian())
                       .normalized()
                       .toRotationMatrix();
    }
    poses.push_back(X);
  }
  return poses;
}

ReachMapCheck check_reach_map(const ReachMap& map, const ArmKinematics& arm, int n, uint64_t seed,
                              const IkOptions& ik) {
  ReachMapCheck check;
  check.X = reach_check_poses(arm, n, seed);
  check.poses = int(check.X.size());
  // exact IK on each pose
  std::vector<char> exact(check.X.size(), 0);
  const Eigen::VectorXd middle = 0.5 * (arm.lower() + arm.upper());
  parallel_for(size_t(0), check.X.size(), [&](size_t k) {
    exact[k] = arm.inverse(check.X[k], middle, ik).has_value() ? 1 : 0;
  });
  // and the map
  for (size_t k = 0; k < check.X.size(); ++k) {
    const bool by_map = map.reachable(check.X[k]), by_ik = exact[k] != 0;
    check.reachable += by_ik ? 1 : 0;
    if (by_map == by_ik) {
      ++check.agree;
      continue;
    }
    (by_map ? check.map_only : check.ik_only) += 1;
    check.disagreements.push_back(int(k));
  }
  return check;
}

}  // namespace plinth

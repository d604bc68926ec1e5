// SPDX-License-Identifier: GPL-3.0-or-later
#include "engine/reach_map_check.h"

#include <gtest/gtest.h>

#include <cstdio>

#include "engine/robot.h"

namespace plinth {
namespace {

// whether bin b has a neighbour of the other value: a position cell next to it (26 of them),
// or an approach cell next to it on the same face, or a roll next to it
bool on_the_frontier(const ReachMap& map, uint64_t b) {
  const ReachMap::Coordinates c = map.coordinates(b);
  const bool value = map.reached(b);
  const auto differs = [&](ReachMap::Coordinates n) {
    if (n.x < 0 || n.y < 0 || n.z < 0 || n.x >= map.cells || n.y >= map.cells || n.z >= map.cells ||
        n.u < 0 || n.v < 0 || n.u >= map.direction_cells || n.v >= map.direction_cells) {
      return !value;  // beyond the cube: unreached
    }
    n.roll = (n.roll + map.rolls) % map.rolls;
    return map.reached(map.bin_at(n)) != value;
  };
  for (int dx = -1; dx <= 1; ++dx) {
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dz = -1; dz <= 1; ++dz) {
        for (int du = -1; du <= 1; ++du) {
          for (int dv = -1; dv <= 1; ++dv) {
            ReachMap::Coordinates n = c;
            n.x += dx, n.y += dy, n.z += dz, n.u += du, n.v += dv;
            if (differs(n)) {
              return true;
            }
          }
        }
      }
    }
  }
  return false;
}

TEST(ReachMapCheck, TheMapAgreesWithExactIkOnTenThousandHandPoses) {
  // the UR5 at 3 cm and 216 approach directions (the default 5 cm and 54 agree on 96.7%:
  // bench/README.md)
  const ArmChain chain =
      read_arm_chain(std::string(PLINTH_ROBOTS) + "/ur5.urdf", "base_link", "tool0");
  const ArmKinematics arm(chain);
  ReachMapOptions options;
  options.voxel = 0.03;
  options.direction_cells = 6;
  options.missing = 5e-4;
  const ReachMap map = build_reach_map(chain, options);
  const int n = 10000;
  const ReachMapCheck check = check_reach_map(map, arm, n, 5);
  ASSERT_EQ(check.poses, n);
  // where the disagreements are: bins next to one of the other value
  int frontier = 0;
  for (int k : check.disagreements) {
    const auto b = map.bin(check.X[size_t(k)]);
    frontier += b && on_the_frontier(map, *b) ? 1 : 0;
  }
  const int disagree = n - check.agree;
  std::printf(
      "map vs IK: %d of %d agree (map only %d, IK only %d); %d of %d disagreements on the map's "
      "frontier; %d reachable\n",
      check.agree, n, check.map_only, check.ik_only, frontier, disagree, check.reachable);
  EXPECT_GE(check.agree, n * 98 / 100);
  EXPECT_EQ(check.map_only + check.ik_only, disagree);
  EXPECT_GE(frontier, disagree * 95 / 100);
  // (the map over-approximates: a bin is reached when any pose in it is, so it says yes where
  // IK says no far more often than the other way round)
  EXPECT_LT(check.ik_only, disagree / 4);
  // both kinds were asked about
  EXPECT_GT(check.reachable, n / 2);
  EXPECT_LT(check.reachable, n * 9 / 10);
}

TEST(ReachMapCheck, PosesAreSeededAndHalfOfThemFromJointValues) {
  const ArmKinematics arm(
      read_arm_chain(std::string(PLINTH_ROBOTS) + "/ur5.urdf", "base_link", "tool0"));
  const auto a = reach_check_poses(arm, 100, 7), b = reach_check_poses(arm, 100, 7);
  const auto c = reach_check_poses(arm, 100, 8);
  ASSERT_EQ(a.size(), 100u);
  EXPECT_TRUE(a[1].isApprox(b[1]));
  EXPECT_FALSE(a[1].isApprox(c[1]));
  // the even ones are the arm's own poses: IK finds them
  const Eigen::VectorXd middle = 0.5 * (arm.lower() + arm.upper());
  for (int k = 0; k < 10; k += 2) {
    EXPECT_TRUE(arm.inverse(a[size_t(k)], middle).has_value());
  }
  // the odd ones lie in the ball of the reach bound
  for (int k = 1; k < 100; k += 2) {
    EXPECT_LE(a[size_t(k)].translation().norm(), arm.reach_bound());
  }
}

}  // namespace
}  // namespace plinth

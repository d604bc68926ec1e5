// SPDX-License-Identifier: GPL-3.0-or-later
#include "kernels/reach_map.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <atomic>
#include <random>
#include <set>

#include "engine/robot.h"

namespace plinth {
namespace {

ArmChain ur5_chain() {
  return read_arm_chain(std::string(PLINTH_ROBOTS) + "/ur5.urdf", "base_link", "tool0");
}

// the UR5's map at 5 cm and 54 approach directions, built once for the tests here
const ReachMap& ur5_map() {
  static const ReachMap map = build_reach_map(ur5_chain(), ReachMapOptions{});
  return map;
}

// a rotation drawn uniformly (a normalized 4D Gaussian)
Eigen::Matrix3d random_rotation(std::mt19937_64& rng) {
  std::normal_distribution<double> n;
  Eigen::Quaterniond r(n(rng), n(rng), n(rng), n(rng));
  return r.normalized().toRotationMatrix();
}

TEST(ReachMap, BinsAndCoordinatesRoundTrip) {
  const ReachMap& map = ur5_map();
  EXPECT_EQ(map.rolls, 1);  // the UR5's wrist turns the tool freely
  EXPECT_NEAR(map.key_offset, 0.0823, 1e-12);
  EXPECT_EQ(map.bits.size(), (map.bins() + 63) / 64);
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < 1000; ++k) {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.linear() = random_rotation(rng);
    X.translation() = Eigen::Vector3d(u(rng), u(rng), u(rng));
    const auto b = map.bin(X);
    ASSERT_TRUE(b);
    const ReachMap::Coordinates c = map.coordinates(*b);
    EXPECT_EQ(map.bin_at(c), *b);
    // the position cell holds the key point: the wrist, 0.0823 m behind the flange
    const Eigen::Vector3d p_BK = X.translation() - 0.0823 * X.linear().col(2);
    const Eigen::Vector3d lo = map.origin + map.voxel * Eigen::Vector3d(c.x, c.y, c.z);
    EXPECT_TRUE((p_BK.array() >= lo.array() - 1e-12).all() &&
                (p_BK.array() <= lo.array() + map.voxel + 1e-12).all());
    // the approach cell's face is the approach's largest component
    int m = 0;
    X.linear().col(2).cwiseAbs().maxCoeff(&m);
    EXPECT_EQ(c.face / 2, m);
  }
  // beyond the cube: no bin
  Eigen::Isometry3d far = Eigen::Isometry3d::Identity();
  far.translation() = Eigen::Vector3d(0, 0, 5);
  EXPECT_FALSE(map.bin(far));
  EXPECT_FALSE(map.reachable(far));
}

TEST(ReachMap, RollBinsSplitTurnsAboutTheApproach) {
  ReachMapOptions options;
  options.rolls = 8;
  options.max_samples = 1;  // one round: the bins are what is tested
  const ReachMap map = build_reach_map(ur5_chain(), options);
  ASSERT_EQ(map.rolls, 8);
  // eight turns about the same approach axis land in eight roll bins of one direction cell
  std::set<int> rolls;
  std::set<uint64_t> directions;
  for (int k = 0; k < 8; ++k) {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 1, 0).normalized()).toRotationMatrix() *
                 Eigen::AngleAxisd(2 * M_PI * (k + 0.5) / 8, Eigen::Vector3d::UnitZ());
    X.translation() = Eigen::Vector3d(0.4, 0.1, 0.2);
    ReachMap::Coordinates c = map.coordinates(*map.bin(X));
    rolls.insert(c.roll);
    c.roll = 0;
    directions.insert(map.bin_at(c));
  }
  EXPECT_EQ(rolls.size(), 8u);
  EXPECT_EQ(directions.size(), 1u);
}

TEST(ReachMap, HoldsThePosesOfRandomJointValues) {
  const ReachMap& map = ur5_map();
  EXPECT_GE(map.rounds, 2);
  EXPECT_LT(map.missing, ReachMapOptions{}.missing);
  const ArmChain chain = ur5_chain();
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> u(-2 * M_PI, 2 * M_PI);
  int held = 0;
  const int trials = 10000;
  for (int k = 0; k < trials; ++k) {
    double q[6];
    for (double& v : q) {
      v = u(rng);
    }
    held += map.reachable(chain_forward(chain, q)) ? 1 : 0;
  }
  // (the map misses about `missing` of the joint space: 2 in 10,000)
  EXPECT_GE(held, trials * 9990 / 10000);
}

TEST(ReachMap, IsTheSameForOneAndTwoThreads) {
  ReachMapOptions options;
  options.voxel = 0.1;
  options.direction_cells = 2;
  ReachMap maps[2];
  for (int threads : {1, 2}) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, size_t(threads));
    maps[threads - 1] = build_reach_map(ur5_chain(), options);
  }
  EXPECT_EQ(maps[0].samples, maps[1].samples);
  EXPECT_TRUE(maps[0].bits == maps[1].bits);
  EXPECT_GT(maps[0].reached_bins(), 0u);
}

TEST(ReachMap, RejectsBadOptions) {
  const ArmChain chain = ur5_chain();
  ReachMapOptions options;
  options.voxel = 0;
  EXPECT_THROW(build_reach_map(chain, options), std::invalid_argument);
  options.voxel = 1e-4;  // 2.4e4 cells a side
  EXPECT_THROW(build_reach_map(chain, options), std::invalid_argument);
  options = {};
  options.direction_cells = 0;
  EXPECT_THROW(build_reach_map(chain, options), std::invalid_argument);
  options = {};
  options.rolls = -1;
  EXPECT_THROW(build_reach_map(chain, options), std::invalid_argument);
}

}  // namespace
}  // namespace plinth

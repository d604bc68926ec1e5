// SPDX-License-Identifier: GPL-3.0-or-later
// The reach test's kinematics (kernels/arm_kinematics, orocos KDL) on the shipped UR5: forward
// kinematics, inverse kinematics of reachable hand poses (random joint values' FK, solved from
// the middle of the joint ranges) and of poses within the arm's length bound that it cannot
// take (every start tried), per call.
#include <benchmark/benchmark.h>

#include <random>

#include "engine/robot.h"
#include "kernels/arm_kinematics.h"

namespace plinth::bench {
namespace {

const ArmKinematics& ur5() {
  static const ArmKinematics arm(
      read_arm_chain(std::string(PLINTH_SOURCE_DIR) + "/datasets/robots/ur5.urdf", "base_link",
                     "tool0"));
  return arm;
}

std::vector<Eigen::VectorXd> random_joints(int n, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-M_PI, M_PI);
  std::vector<Eigen::VectorXd> qs;
  for (int k = 0; k < n; ++k) {
    Eigen::VectorXd q(6);
    for (int i = 0; i < 6; ++i) {
      q(i) = u(rng);
    }
    qs.push_back(q);
  }
  return qs;
}

void BM_Forward(benchmark::State& state) {
  const ArmKinematics& arm = ur5();
  const std::vector<Eigen::VectorXd> qs = random_joints(256, 1);
  size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(arm.forward(qs[k++ % qs.size()]));
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_Forward)->Name("Reach/forward/ur5");

void BM_InverseReachable(benchmark::State& state) {
  const ArmKinematics& arm = ur5();
  std::vector<Eigen::Isometry3d> poses;
  for (const Eigen::VectorXd& q : random_joints(256, 2)) {
    poses.push_back(arm.forward(q));
  }
  const Eigen::VectorXd middle = 0.5 * (arm.lower() + arm.upper());
  size_t k = 0;
  int64_t solved = 0;
  for (auto _ : state) {
    solved += arm.inverse(poses[k++ % poses.size()], middle).has_value() ? 1 : 0;
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["solved"] = double(solved) / double(state.iterations());
}
BENCHMARK(BM_InverseReachable)->Name("Reach/inverse_reachable/ur5")->Unit(benchmark::kMicrosecond);

void BM_InverseUnreachable(benchmark::State& state) {
  const ArmKinematics& arm = ur5();
  // 1.1 m up over the base, tool pointing up: within the length bound (1.19 m), beyond the arm
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(0.3, 0.0, 1.1);
  const Eigen::VectorXd middle = 0.5 * (arm.lower() + arm.upper());
  int64_t solved = 0;
  for (auto _ : state) {
    solved += arm.inverse(X, middle).has_value() ? 1 : 0;
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["solved"] = double(solved) / double(state.iterations());
}
BENCHMARK(BM_InverseUnreachable)
    ->Name("Reach/inverse_unreachable/ur5")
    ->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace plinth::bench

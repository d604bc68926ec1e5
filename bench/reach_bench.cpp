// SPDX-License-Identifier: GPL-3.0-or-later
// The reach test's kinematics (kernels/arm_kinematics, orocos KDL) on the shipped UR5: forward
// kinematics, inverse kinematics of reachable hand poses (random joint values' FK, solved from
// the middle of the joint ranges) and of poses within the arm's length bound that it cannot
// take (every start tried), per call.
#include <benchmark/benchmark.h>
#include <tbb/task_arena.h>

#include <random>

#include "engine/reach.h"
#include "engine/robot.h"
#include "kernels/arm_kinematics.h"
#include "kernels/reach_map.h"

namespace plinth::bench {
namespace {

const ArmKinematics& ur5() {
  static const ArmKinematics arm(read_arm_chain(
      std::string(PLINTH_SOURCE_DIR) + "/datasets/robots/ur5.urdf", "base_link", "tool0"));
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

// the same with the chain's own product of transforms (kernels/arm_chain), what the map samples
void BM_ChainForward(benchmark::State& state) {
  const ArmChain& chain = ur5().chain();
  const std::vector<Eigen::VectorXd> qs = random_joints(256, 1);
  size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(chain_forward(chain, qs[k++ % qs.size()].data()));
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_ChainForward)->Name("Reach/chain_forward/ur5");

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

// the reachability map of the UR5 at VOXEL_MM millimetres and DIRECTION_CELLS cells a cube-face
// edge, built on every thread the pool has (2 here); its size as counters
void BM_MapBuild(benchmark::State& state) {
  ReachMapOptions options;
  options.voxel = double(state.range(0)) / 1000;
  options.direction_cells = int(state.range(1));
  ReachMap map;
  for (auto _ : state) {
    map = build_reach_map(ur5().chain(), options);
    benchmark::DoNotOptimize(map.bits.data());
  }
  state.counters["bins"] = double(map.bins());
  state.counters["reached"] = double(map.reached_bins());
  state.counters["MB"] = double(map.bits.size() * 8) / 1e6;
  state.counters["samples"] = double(map.samples);
  state.counters["threads"] = tbb::this_task_arena::max_concurrency();
}
BENCHMARK(BM_MapBuild)
    ->Name("Reach/map_build/ur5")
    ->ArgNames({"voxel_mm", "direction_cells"})
    ->Args({50, 3})
    ->Args({20, 3})
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();

// the reach test from the 5 cm map for one placement: the hand at the placement and 10 cm above
// it, two lookups (what the search does per candidate instead of two IK solves)
void BM_MapQuery(benchmark::State& state) {
  static const auto map = std::make_shared<const ReachMap>(build_reach_map(ur5().chain(), {}));
  ReachOptions options;
  options.arm = std::shared_ptr<const ArmKinematics>(&ur5(), [](const ArmKinematics*) {});
  options.map = map;
  // placements of a top-grasped object around the base, 0.2 to 1.0 m out
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> radius(0.2, 1.0), angle(-M_PI, M_PI), height(-0.3, 0.3);
  std::vector<Eigen::Isometry3d> X_WO(256);
  for (Eigen::Isometry3d& X : X_WO) {
    const double r = radius(rng), a = angle(rng);
    X = Eigen::Translation3d(r * std::cos(a), r * std::sin(a), height(rng)) *
        Eigen::AngleAxisd(angle(rng), Eigen::Vector3d::UnitZ());
  }
  Eigen::Isometry3d X_OT = Eigen::Isometry3d::Identity();
  X_OT.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
  X_OT.translation() = Eigen::Vector3d(0, 0, 0.05);
  const Eigen::Vector3d g_W(0, 0, -1);
  size_t k = 0;
  int64_t reached = 0;
  for (auto _ : state) {
    reached += map_reaches(options, X_OT, X_WO[k++ % X_WO.size()], g_W) ? 1 : 0;
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["reached"] = double(reached) / double(state.iterations());
}
BENCHMARK(BM_MapQuery)->Name("Reach/map_query/ur5")->Unit(benchmark::kNanosecond);

}  // namespace
}  // namespace plinth::bench

// SPDX-License-Identifier: GPL-3.0-or-later
#include "engine/reach.h"

#include <gtest/gtest.h>

#include "engine/placement.h"
#include "engine/robot.h"
#include "tests/engine/test_placement.h"

namespace plinth {
namespace {

using test::prepare;

ReachOptions ur5_at(const Eigen::Vector3d& p_WB) {
  ReachOptions r;
  r.arm = std::make_shared<const ArmKinematics>(
      read_arm_chain(std::string(PLINTH_ROBOTS) + "/ur5.urdf", "base_link", "tool0"));
  r.X_WB.translation() = p_WB;
  return r;
}

TEST(Reach, TheTopGraspIsOverTheCoGPointingDown) {
  const Model box = load_model("gen:box");  // 0.2 x 0.1 x 0.05
  const Eigen::Isometry3d X_OT = top_grasp(box);
  EXPECT_NEAR(X_OT.translation().z(), box.mesh.V.col(2).maxCoeff(), 1e-12);
  EXPECT_NEAR(X_OT.translation().x(), box.centroid().x(), 1e-12);
  EXPECT_TRUE((X_OT.linear() * Eigen::Vector3d::UnitZ()).isApprox(-Eigen::Vector3d::UnitZ()));
}

// every placement on the 3 m table, for a UR5 at its -x end
PlacementOptions wide_table_options() {
  PlacementOptions options;
  options.all = true;
  options.clearance = false;
  options.reach = ur5_at({-1.3, 0.0, 0.75});
  return options;
}

// a UR5 at one end of a 3 m table: a cube set down near it is reachable, at the far end not
TEST(Reach, OnAWideTableFarPlacementsAreRejectedAndNearOnesAccepted) {
  const auto cube = prepare("gen:cube");
  const auto table = prepare("gen:table:x=3,y=1");
  PlacementOptions options = wide_table_options();

  const PlacementResult near = place(*cube, *table, {-0.8, 0.1, 0.75}, options);
  ASSERT_FALSE(near.placements.empty()) << near.note;
  const Eigen::Isometry3d X_OT = top_grasp(cube->model());
  for (const Placement& p : near.placements) {
    ASSERT_EQ(p.q_reach.size(), 6);
    ASSERT_EQ(p.q_preplace.size(), 6);
    // the joints put the hand on the grasp, and 10 cm above it before
    const Eigen::Isometry3d X_WT = options.reach->X_WB * options.reach->arm->forward(p.q_reach);
    EXPECT_LT((X_WT.translation() - (p.X_WO * X_OT).translation()).norm(), 1e-3);
    const Eigen::Isometry3d X_WT_pre =
        options.reach->X_WB * options.reach->arm->forward(p.q_preplace);
    EXPECT_NEAR(X_WT_pre.translation().z() - X_WT.translation().z(), 0.10, 1e-3);
  }

  const PlacementResult far = place(*cube, *table, {1.2, 0.1, 0.75}, options);
  EXPECT_TRUE(far.placements.empty());
  EXPECT_GT(far.rejected[size_t(PlacementTest::kReach)], 0);
  EXPECT_EQ(far.rejected[size_t(PlacementTest::kReach)] +
                far.rejected[size_t(PlacementTest::kStability)] +
                far.rejected[size_t(PlacementTest::kInclusion)] +
                far.rejected[size_t(PlacementTest::kConvexity)],
            far.candidates);
  // without the robot the far end is as good as the near one
  options.reach.reset();
  EXPECT_FALSE(place(*cube, *table, {1.2, 0.1, 0.75}, options).placements.empty());
}

// the same with the UR5's map: the map answers the far end, exact IK confirms what is reported
TEST(Reach, WithAMapTheMapRejectsAndExactIkConfirmsTheReportedPlacements) {
  const auto cube = prepare("gen:cube");
  const auto table = prepare("gen:table:x=3,y=1");
  PlacementOptions options = wide_table_options();
  options.reach->map =
      std::make_shared<const ReachMap>(build_reach_map(options.reach->arm->chain(), {}));

  const PlacementResult far = place(*cube, *table, {1.2, 0.1, 0.75}, options);
  EXPECT_TRUE(far.placements.empty());
  EXPECT_EQ(far.reach.map_rejected, far.rejected[size_t(PlacementTest::kReach)]);
  EXPECT_GT(far.reach.map_rejected, 0);
  EXPECT_EQ(far.reach.ik_confirmed + far.reach.ik_rejected, 0);  // no IK at all

  const PlacementResult near = place(*cube, *table, {-0.8, 0.1, 0.75}, options);
  ASSERT_FALSE(near.placements.empty()) << near.note;
  // every reported placement is confirmed by IK, and only those were solved
  EXPECT_EQ(near.reach.ik_confirmed, int64_t(near.placements.size()));
  for (const Placement& p : near.placements) {
    EXPECT_TRUE(p.reach_by_map);
    ASSERT_EQ(p.q_reach.size(), 6);
    const Eigen::Isometry3d X_WT = options.reach->X_WB * options.reach->arm->forward(p.q_reach);
    EXPECT_LT((X_WT.translation() - (p.X_WO * top_grasp(cube->model())).translation()).norm(),
              1e-3);
  }
  // the same placements as exact IK alone finds
  ReachOptions by_ik = *options.reach;
  by_ik.map.reset();
  options.reach = by_ik;
  const PlacementResult exact = place(*cube, *table, {-0.8, 0.1, 0.75}, options);
  EXPECT_EQ(exact.placements.size(), near.placements.size());
  EXPECT_EQ(exact.reach.map_rejected, 0);
}

}  // namespace
}  // namespace plinth

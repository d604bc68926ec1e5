// SPDX-License-Identifier: GPL-3.0-or-later
#include "kernels/arm_chain.h"

#include <gtest/gtest.h>

#include <random>

#include "engine/robot.h"
#include "kernels/arm_kinematics.h"
#include "tests/kernels/ur5_dh.h"

namespace plinth {
namespace {

ArmChain ur5_chain() {
  return read_arm_chain(std::string(PLINTH_ROBOTS) + "/ur5.urdf", "base_link", "tool0");
}

TEST(ArmChain, ForwardKinematicsMatchesTheUr5DhTable) {
  const ArmChain chain = ur5_chain();
  ASSERT_EQ(chain.dof(), 6);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-M_PI, M_PI);
  for (int k = 0; k < 100; ++k) {
    double q[6];
    for (double& v : q) {
      v = u(rng);
    }
    const Eigen::Isometry3d X = chain_forward(chain, q), Y = test::ur5_dh_pose(q);
    EXPECT_LT((X.translation() - Y.translation()).norm(), 1e-12);
    EXPECT_LT((X.linear() - Y.linear()).norm(), 1e-12);
  }
}

TEST(ArmChain, ForwardKinematicsMovesPrismaticJointsAlongTheirAxes) {
  // a slide along y of 0.3, then a turn about z at 1 m along x
  ArmChain chain;
  ArmJoint slide;
  slide.type = ArmJoint::Type::kPrismatic;
  slide.axis = Eigen::Vector3d(0, 2, 0);  // not unit: the motion is q along the unit axis
  slide.lower = -1;
  slide.upper = 1;
  ArmJoint turn;
  turn.type = ArmJoint::Type::kRevolute;
  turn.X_PJ.translation() = Eigen::Vector3d(1, 0, 0);
  turn.lower = -M_PI;
  turn.upper = M_PI;
  ArmJoint tool;
  tool.X_PJ.translation() = Eigen::Vector3d(0.5, 0, 0);
  chain.joints = {slide, turn, tool};
  const double q[2] = {0.3, M_PI / 2};
  const Eigen::Isometry3d X = chain_forward(chain, q);
  EXPECT_TRUE(X.translation().isApprox(Eigen::Vector3d(1, 0.8, 0), 1e-12))
      << X.translation().transpose();
  EXPECT_NEAR(chain_reach_bound(chain), 1 + 0.5 + 2, 1e-12);
}

TEST(ArmChain, TheUr5RollsFreelyAndAShortWristDoesNot) {
  ArmChain chain = ur5_chain();
  EXPECT_TRUE(chain_rolls_freely(chain));
  // its wrist point: the last joint's frame, d6 = 0.0823 m behind the flange
  EXPECT_NEAR(chain_wrist_offset(chain), 0.0823, 1e-12);
  // half a turn of range is not a free roll
  ArmChain short_wrist = chain;
  for (auto j = short_wrist.joints.rbegin(); j != short_wrist.joints.rend(); ++j) {
    if (j->type != ArmJoint::Type::kFixed) {
      j->lower = -M_PI / 2;
      j->upper = M_PI / 2;
      break;
    }
  }
  EXPECT_FALSE(chain_rolls_freely(short_wrist));
  EXPECT_EQ(chain_wrist_offset(short_wrist), 0.0);
  // nor is a tool off the last joint's axis
  chain.joints.back().X_PJ.translation() += Eigen::Vector3d(0.05, 0, 0);
  EXPECT_FALSE(chain_rolls_freely(chain));
}

TEST(ArmChain, AgreesWithKdlsForwardKinematicsOnTheDualArmTorso) {
  const ArmChain chain = read_arm_chain(std::string(PLINTH_ROBOTS) + "/dual_arm_torso.urdf",
                                        "base_link", "left_tool0");
  const ArmKinematics arm(chain);
  std::mt19937_64 rng(4);
  for (int k = 0; k < 50; ++k) {
    Eigen::VectorXd q(arm.dof());
    for (int i = 0; i < arm.dof(); ++i) {
      q(i) = std::uniform_real_distribution<double>(arm.lower()(i), arm.upper()(i))(rng);
    }
    const Eigen::Isometry3d X = chain_forward(chain, q.data()), Y = arm.forward(q);
    EXPECT_LT((X.translation() - Y.translation()).norm(), 1e-12);
    EXPECT_LT((X.linear() - Y.linear()).norm(), 1e-12);
  }
}

}  // namespace
}  // namespace plinth

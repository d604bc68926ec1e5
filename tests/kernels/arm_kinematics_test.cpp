// SPDX-License-Identifier: GPL-3.0-or-later
#include "kernels/arm_kinematics.h"

#include <gtest/gtest.h>

#include <random>

#include "engine/robot.h"
#include "tests/kernels/ur5_dh.h"

namespace plinth {
namespace {

Eigen::Isometry3d dh_pose(const Eigen::VectorXd& q) { return test::ur5_dh_pose(q.data()); }

ArmKinematics ur5() {
  return ArmKinematics(
      read_arm_chain(std::string(PLINTH_ROBOTS) + "/ur5.urdf", "base_link", "tool0"));
}

Eigen::VectorXd random_q(std::mt19937_64& rng, double range) {
  std::uniform_real_distribution<double> u(-range, range);
  Eigen::VectorXd q(6);
  for (int i = 0; i < 6; ++i) {
    q(i) = u(rng);
  }
  return q;
}

TEST(ArmKinematics, TheShippedUr5MatchesItsDhTable) {
  const ArmKinematics arm = ur5();
  ASSERT_EQ(arm.dof(), 6);
  // at zero: stretched out along -x, the wrist offsets along -y, the flange just below the base
  const Eigen::Isometry3d X0 = arm.forward(Eigen::VectorXd::Zero(6));
  EXPECT_TRUE(X0.translation().isApprox(Eigen::Vector3d(-0.81725, -0.19145, -0.005491), 1e-9))
      << X0.translation().transpose();
  std::mt19937_64 rng(1);
  for (int k = 0; k < 100; ++k) {
    const Eigen::VectorXd q = random_q(rng, M_PI);
    const Eigen::Isometry3d X = arm.forward(q), Y = dh_pose(q);
    EXPECT_LT((X.translation() - Y.translation()).norm(), 1e-12);
    EXPECT_LT((X.linear() - Y.linear()).norm(), 1e-12);
  }
  EXPECT_THROW(arm.forward(Eigen::VectorXd::Zero(5)), std::invalid_argument);
}

TEST(ArmKinematics, InverseRoundTripsWithinAMillimetreAndADegree) {
  const ArmKinematics arm = ur5();
  std::mt19937_64 rng(2);
  int solved = 0;
  const int trials = 200;
  for (int k = 0; k < trials; ++k) {
    const Eigen::Isometry3d X = arm.forward(random_q(rng, M_PI));
    const auto q = arm.inverse(X, Eigen::VectorXd::Zero(6));
    if (!q) {
      continue;
    }
    ++solved;
    const Eigen::Isometry3d Y = arm.forward(*q);
    EXPECT_LT((X.translation() - Y.translation()).norm(), 1e-3);
    EXPECT_LT(Eigen::AngleAxisd(X.linear() * Y.linear().transpose()).angle(), M_PI / 180);
    EXPECT_TRUE((q->array() >= arm.lower().array()).all() &&
                (q->array() <= arm.upper().array()).all());
  }
  EXPECT_EQ(solved, trials);
}

TEST(ArmKinematics, PosesBeyondTheReachAreRejected) {
  const ArmKinematics arm = ur5();
  // the arm spans about 0.95 m from its shoulder: 1.5 m out and 2 m up are beyond it
  for (const Eigen::Vector3d& p : {Eigen::Vector3d(1.5, 0, 0.1), Eigen::Vector3d(0, 0, 2.0)}) {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.translation() = p;
    EXPECT_FALSE(arm.inverse(X, Eigen::VectorXd::Zero(6)).has_value()) << p.transpose();
  }
}

TEST(ArmKinematics, LimitsAreHonoured) {
  // the first joint limited to [0, 0.5]: a pose that needs it at 1 rad has no solution within
  // them, one at 0.25 rad has
  ArmChain chain = read_arm_chain(std::string(PLINTH_ROBOTS) + "/ur5.urdf", "base_link", "tool0");
  chain.joints[0].lower = 0;
  chain.joints[0].upper = 0.5;
  const ArmKinematics arm(chain);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(6);
  q << 0.25, -1.0, 1.2, -0.5, 0.7, 0.3;
  const auto inside = arm.inverse(arm.forward(q), Eigen::VectorXd::Zero(6));
  ASSERT_TRUE(inside.has_value());
  EXPECT_GE((*inside)(0), 0.0);
  EXPECT_LE((*inside)(0), 0.5);
  // a pose whose base turn is 1 rad from every solution's within [0, 0.5]: the arm turned to
  // point 2.5 rad away (the first joint's two solutions differ by about pi)
  q(0) = 2.2;
  EXPECT_FALSE(arm.inverse(arm.forward(q), Eigen::VectorXd::Zero(6)).has_value());
  ArmChain bad = chain;
  bad.joints[1].lower = 1;
  bad.joints[1].upper = 0;
  EXPECT_THROW(ArmKinematics{bad}, std::invalid_argument);
}

TEST(ArmKinematics, TheDualArmTorsoGivesEitherArmWithTheWaist) {
  const std::string urdf = std::string(PLINTH_ROBOTS) + "/dual_arm_torso.urdf";
  const ArmKinematics left(read_arm_chain(urdf, "base_link", "left_tool0"));
  const ArmKinematics right(read_arm_chain(urdf, "base_link", "right_tool0"));
  ASSERT_EQ(left.dof(), 7);  // the waist and six arm joints
  ASSERT_EQ(right.dof(), 7);
  // at zero the arms reach out to either side, mirror images across the torso
  const Eigen::Vector3d l = left.forward(Eigen::VectorXd::Zero(7)).translation();
  const Eigen::Vector3d r = right.forward(Eigen::VectorXd::Zero(7)).translation();
  EXPECT_GT(l.y(), 0.1);
  EXPECT_LT(r.y(), -0.1);
  EXPECT_NEAR(l.y(), -r.y(), 1e-9);
  // the waist turns both: a quarter turn takes the left hand to where -x was
  Eigen::VectorXd q = Eigen::VectorXd::Zero(7);
  q(0) = M_PI / 2;
  const Eigen::Vector3d l90 = left.forward(q).translation();
  EXPECT_NEAR(l90.x(), -l.y(), 1e-9);
  EXPECT_NEAR(l90.y(), l.x(), 1e-9);
  // inverse kinematics through the waist
  std::mt19937_64 rng(3);
  for (int k = 0; k < 20; ++k) {
    Eigen::VectorXd p = random_q(rng, 1.5).head(6);
    Eigen::VectorXd qq(7);
    qq << 0.3 * p(0), p;
    const Eigen::Isometry3d X = left.forward(qq);
    const auto s = left.inverse(X, Eigen::VectorXd::Zero(7));
    ASSERT_TRUE(s.has_value());
    EXPECT_LT((left.forward(*s).translation() - X.translation()).norm(), 1e-3);
  }
}

}  // namespace
}  // namespace plinth

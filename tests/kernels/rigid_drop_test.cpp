// SPDX-License-Identifier: GPL-3.0-or-later
#include "kernels/rigid_drop.h"

#include <gtest/gtest.h>

#include <cmath>

namespace plinth {
namespace {

// the corners of the box [lo, hi]
MatX3d box(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  MatX3d P(8, 3);
  for (int k = 0; k < 8; ++k) {
    P.row(k) << (k & 1 ? hi.x() : lo.x()), (k & 2 ? hi.y() : lo.y()), (k & 4 ? hi.z() : lo.z());
  }
  return P;
}

Eigen::Isometry3d at(double x, double y, double z) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(x, y, z);
  return X;
}

// a 10 cm cube, frame at its bottom centre, on a 1 m slab whose top is z = 0
const MatX3d kCube = box({-0.05, -0.05, 0}, {0.05, 0.05, 0.1});
const MatX3d kSlab = box({-0.5, -0.5, -0.05}, {0.5, 0.5, 0});
const Eigen::Vector3d kCubeCoM(0, 0, 0.05);

TEST(RigidDrop, ACubeRestingOnASlabStays) {
  const DropResult r = rigid_drop({kCube}, kCubeCoM, {kSlab}, at(0.1, 0.2, 0.0));
  EXPECT_LT(r.moved, 1e-3);
  EXPECT_LT(r.turned, 1e-3);
  EXPECT_NEAR(r.X_WO.translation().x(), 0.1, 1e-3);
}

TEST(RigidDrop, ACubeWithItsCoGPastTheEdgeFalls) {
  // the slab's edge at x = 0.5, the cube's centre 2 cm beyond it
  const DropResult r = rigid_drop({kCube}, kCubeCoM, {kSlab}, at(0.52, 0.0, 0.0));
  EXPECT_GT(r.moved, 0.05);
  EXPECT_GT(r.turned, 0.3);
}

TEST(RigidDrop, FrictionHoldsOnAGentleSlopeNotOnASteepOne) {
  auto on_slope = [](double degrees) {
    const double a = degrees * M_PI / 180;
    Eigen::Isometry3d R_WS = Eigen::Isometry3d::Identity();
    R_WS.linear() = Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX()).toRotationMatrix();
    // the slab turned about x; the cube on it, turned with it
    MatX3d slab = kSlab;
    for (Eigen::Index k = 0; k < slab.rows(); ++k) {
      slab.row(k) = (R_WS * slab.row(k).transpose()).transpose();
    }
    return rigid_drop({kCube}, kCubeCoM, {slab}, R_WS);
  };
  const DropResult gentle = on_slope(15);  // tan 15° = 0.27 < friction 1
  EXPECT_LT(gentle.moved, 0.01);
  EXPECT_LT(gentle.turned, 0.17);
  const DropResult steep = on_slope(55);  // tan 55° = 1.43 > 1
  EXPECT_GT(steep.moved, 0.05);
}

TEST(RigidDrop, ACompoundObjectAndItsErrors) {
  // an L of two boxes standing on its long foot: stays; on its short end with the CoG beyond
  // it: falls over
  const MatX3d foot = box({0, -0.025, 0}, {0.2, 0.025, 0.03});
  const MatX3d upright = box({0, -0.025, 0}, {0.03, 0.025, 0.15});
  const Eigen::Vector3d com(0.068, 0, 0.043);
  EXPECT_LT(rigid_drop({foot, upright}, com, {kSlab}, at(0, 0, 0)).moved, 1e-3);
  Eigen::Isometry3d on_end = Eigen::Isometry3d::Identity();
  on_end.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY()).toRotationMatrix();
  on_end.translation() = Eigen::Vector3d(0, 0, 0.2);  // the foot's end (x = 0.2) down on z = 0
  EXPECT_GT(rigid_drop({foot, upright}, com, {kSlab}, on_end).turned, 0.5);
  EXPECT_THROW(rigid_drop({}, com, {kSlab}, on_end), std::invalid_argument);
}

}  // namespace
}  // namespace plinth

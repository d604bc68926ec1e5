// SPDX-License-Identifier: GPL-3.0-or-later
// The UR5's standard DH table, as datasets/robots/ur5.urdf is written from it: the reference
// the kinematics tests check the shipped arm against.
#pragma once

#include <Eigen/Geometry>
#include <cmath>

namespace plinth::test {

inline constexpr double kUr5A[6] = {0, -0.425, -0.39225, 0, 0, 0};
inline constexpr double kUr5D[6] = {0.089159, 0, 0, 0.10915, 0.09465, 0.0823};
inline constexpr double kUr5Alpha[6] = {M_PI / 2, 0, 0, M_PI / 2, -M_PI / 2, 0};

/// The DH product Rz(q) Tz(d) Tx(a) Rx(alpha), joint by joint.
inline Eigen::Isometry3d ur5_dh_pose(const double* q) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  for (int i = 0; i < 6; ++i) {
    X = X * Eigen::AngleAxisd(q[i], Eigen::Vector3d::UnitZ()) *
        Eigen::Translation3d(kUr5A[i], 0, kUr5D[i]) *
        Eigen::AngleAxisd(kUr5Alpha[i], Eigen::Vector3d::UnitX());
  }
  return X;
}

}  // namespace plinth::test

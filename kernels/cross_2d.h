// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <Eigen/Core>

namespace plinth {

/// The z component of u x v for 2D vectors: twice the signed area of the triangle they span
/// (positive when v turns counter-clockwise from u).
inline double cross_2d(const Eigen::Vector2d& u, const Eigen::Vector2d& v) {
  return u.x() * v.y() - u.y() * v.x();
}

}  // namespace plinth

// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <Eigen/Core>
#include <vector>

namespace plinth {

/// An oriented rectangle in the plane.
struct Rectangle2d {
  Eigen::Vector2d center = Eigen::Vector2d::Zero();
  Eigen::Vector2d axis = Eigen::Vector2d::UnitX();  ///< unit direction of the first side
  Eigen::Vector2d size = Eigen::Vector2d::Zero();   ///< side lengths along axis and its normal
};

/// The smallest-area rectangle holding a convex polygon: one of its sides lies along a hull
/// edge (Freeman and Shapira), so every edge direction is tried. O(h²) for h corners, which is
/// small for cluster hulls; ties go to the first edge.
///
/// hull: convex_hull_2d output (counter-clockwise corners).
Rectangle2d min_area_rectangle(const std::vector<Eigen::Vector2d>& hull);

}  // namespace plinth

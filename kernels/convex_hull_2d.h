// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <Eigen/Core>
#include <vector>

namespace plinth {

/// Convex hull of 2D points (Andrew's monotone chain): the hull's corners counter-clockwise,
/// starting at the lowest-x (then lowest-y) point, collinear points on its edges left out.
/// Fewer than three distinct points give those points; all collinear gives the two ends.
std::vector<Eigen::Vector2d> convex_hull_2d(std::vector<Eigen::Vector2d> points);

/// Removes from `points` those strictly inside (by more than a rounding margin relative to
/// their extent) the polygon of their extremes along x, y, x + y and x - y, which cannot be
/// corners of their convex hull (Akl and Toussaint's filter): the hull of what is left is the
/// same, point for point. O(n); worth it before convex_hull_2d on many points mostly inside
/// (a slab's section of a whole mesh), not on points mostly on their hull.
void drop_inner_points(std::vector<Eigen::Vector2d>& points);

/// Signed area of a polygon (positive when counter-clockwise).
double polygon_area(const std::vector<Eigen::Vector2d>& polygon);

}  // namespace plinth

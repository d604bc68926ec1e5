// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <vector>

namespace plinth {

/// Squared distance from q to the segment [a, b] (a point when a = b).
inline double segment_squared_distance(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                                       const Eigen::Vector2d& q) {
  const Eigen::Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0 ? std::clamp((q - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + t * ab - q).squaredNorm();
}

/// Distance from q to the segment [a, b] (a point when a = b).
inline double segment_distance(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                               const Eigen::Vector2d& q) {
  return std::sqrt(segment_squared_distance(a, b, q));
}

/// Signed distance from q to the boundary of a convex polygon (corners counter-clockwise, as
/// convex_hull_2d gives them): positive inside, negative outside. A polygon of two corners is a
/// segment and of one a point (never positive); an empty one gives -infinity. An edge whose
/// corners lie within rounding of each other (1e-9 of their coordinates) is taken as a corner:
/// its direction is noise, as where a hull keeps one point cut twice.
double convex_polygon_margin(const std::vector<Eigen::Vector2d>& polygon, const Eigen::Vector2d& q);

/// Whether convex_polygon_margin(polygon, q) >= m, sooner: for m > 0, q at least m inside every
/// edge's line (each measured as c / |ab|, as the margin measures its nearest), stopping at the
/// first edge that is not. The same answer, but where two edges' distances tie within rounding
/// and m lies between them.
bool convex_polygon_margin_at_least(const std::vector<Eigen::Vector2d>& polygon,
                                    const Eigen::Vector2d& q, double m);

}  // namespace plinth

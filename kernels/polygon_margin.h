// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <Eigen/Core>
#include <vector>

namespace plinth {

/// Signed distance from q to the boundary of a convex polygon (corners counter-clockwise, as
/// convex_hull_2d gives them): positive inside, negative outside. A polygon of two corners is a
/// segment and of one a point (never positive); an empty one gives -infinity.
double convex_polygon_margin(const std::vector<Eigen::Vector2d>& polygon, const Eigen::Vector2d& q);

/// Whether convex_polygon_margin(polygon, q) >= m, sooner: for m > 0, q at least m inside every
/// edge's line, stopping at the first edge that is not (the same arithmetic, the same answer).
bool convex_polygon_margin_at_least(const std::vector<Eigen::Vector2d>& polygon,
                                    const Eigen::Vector2d& q, double m);

}  // namespace plinth

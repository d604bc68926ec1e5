// SPDX-License-Identifier: GPL-3.0-or-later
#include "kernels/polygon_margin.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace plinth {

namespace {

// the signed distance from q to the line through edge [a, b] (positive on its left), in `left`;
// false for an edge of zero length
bool edge_line_distance(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                        const Eigen::Vector2d& q, double& left) {
  const Eigen::Vector2d ab = b - a;
  const double len = ab.norm();
  if (!(len > 0)) {
    return false;
  }
  left = (ab.x() * (q.y() - a.y()) - ab.y() * (q.x() - a.x())) / len;
  return true;
}

}  // namespace

double convex_polygon_margin(const std::vector<Eigen::Vector2d>& polygon,
                             const Eigen::Vector2d& q) {
  const size_t n = polygon.size();
  if (n == 0) {
    return -std::numeric_limits<double>::infinity();
  }
  if (n == 1) {
    return -(polygon[0] - q).norm();
  }
  if (n == 2) {
    return -segment_distance(polygon[0], polygon[1], q);
  }
  // inside: every edge has q on its left; the margin is the nearest edge line's distance
  bool inside = true;
  double nearest_line = std::numeric_limits<double>::infinity();
  for (size_t k = 0; k < n; ++k) {
    double left;
    if (!edge_line_distance(polygon[k], polygon[k + 1 < n ? k + 1 : 0], q, left)) {
      continue;
    }
    inside = inside && left >= 0;
    nearest_line = std::min(nearest_line, left);
  }
  if (inside) {
    return nearest_line;
  }
  // outside: the nearest boundary point lies on an edge that has q on its outer side (at a
  // corner, on at least one of the corner's two edges), so only those edges are measured
  double nearest_edge = std::numeric_limits<double>::infinity();
  for (size_t k = 0; k < n; ++k) {
    const Eigen::Vector2d& a = polygon[k];
    const Eigen::Vector2d& b = polygon[k + 1 < n ? k + 1 : 0];
    const Eigen::Vector2d ab = b - a;
    if (ab.x() * (q.y() - a.y()) - ab.y() * (q.x() - a.x()) <= 0 && ab.squaredNorm() > 0) {
      nearest_edge = std::min(nearest_edge, segment_distance(a, b, q));
    }
  }
  return -nearest_edge;
}

bool convex_polygon_margin_at_least(const std::vector<Eigen::Vector2d>& polygon,
                                    const Eigen::Vector2d& q, double m) {
  // (a margin of 0 or less, or fewer than three corners: the whole measure)
  const size_t n = polygon.size();
  if (!(m > 0) || n < 3) {
    return convex_polygon_margin(polygon, q) >= m;
  }
  // every edge's line at least m from q on its inner side
  for (size_t k = 0; k < n; ++k) {
    double left;
    if (edge_line_distance(polygon[k], polygon[k + 1 < n ? k + 1 : 0], q, left) && !(left >= m)) {
      return false;
    }
  }
  return true;
}

}  // namespace plinth

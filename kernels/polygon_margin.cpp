// SPDX-License-Identifier: GPL-3.0-or-later
#include "kernels/polygon_margin.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace plinth {

namespace {

// whether edge [a, b] is too short for its line to mean anything: its corners within rounding
// of each other (the same point cut twice from two faces, a hull's near-duplicate corners), its
// direction noise; such an edge is a corner
bool degenerate_edge(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const double scale = a.cwiseAbs().maxCoeff() + b.cwiseAbs().maxCoeff();
  return !((b - a).cwiseAbs().maxCoeff() > 1e-9 * scale);
}

// the signed distance from q to the line through edge [a, b] (positive on its left), in `left`;
// false for a degenerate edge (no line)
bool edge_line_distance(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                        const Eigen::Vector2d& q, double& left) {
  if (degenerate_edge(a, b)) {
    return false;
  }
  const Eigen::Vector2d ab = b - a;
  const double len = ab.norm();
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
  // inside: every edge has q on its left; the margin is the nearest edge line's distance, the
  // edges compared by their squared distances (c² / |ab|², cross-multiplied: no root or
  // division per edge), the nearest one's measured. An edge with q on its right: outside
  bool inside = true, lined = false;
  double best_c = 0, best_len2 = 1;
  for (size_t k = 0; k < n && inside; ++k) {
    const Eigen::Vector2d& a = polygon[k];
    const Eigen::Vector2d& b = polygon[k + 1 < n ? k + 1 : 0];
    if (degenerate_edge(a, b)) {
      continue;
    }
    const Eigen::Vector2d ab = b - a;
    const double c = ab.x() * (q.y() - a.y()) - ab.y() * (q.x() - a.x());
    if (!(c >= 0)) {
      inside = false;
    } else if (const double len2 = ab.squaredNorm();
               !lined || c * c * best_len2 < best_c * best_c * len2) {
      best_c = c;
      best_len2 = len2;
      lined = true;
    }
  }
  // (no edge with a line: the polygon is a point within rounding)
  if (inside && lined) {
    return best_c / std::sqrt(best_len2);
  }
  // outside: the nearest boundary point lies on an edge that has q on its outer side (at a
  // corner, on at least one of the corner's two edges), so only those edges are measured, and
  // the degenerate ones, whose side means nothing (each a corner's distance); squared, one root
  double nearest_edge2 = std::numeric_limits<double>::infinity();
  for (size_t k = 0; k < n; ++k) {
    const Eigen::Vector2d& a = polygon[k];
    const Eigen::Vector2d& b = polygon[k + 1 < n ? k + 1 : 0];
    const Eigen::Vector2d ab = b - a;
    if (degenerate_edge(a, b) || ab.x() * (q.y() - a.y()) - ab.y() * (q.x() - a.x()) <= 0) {
      nearest_edge2 = std::min(nearest_edge2, segment_squared_distance(a, b, q));
    }
  }
  const double nearest_edge = std::sqrt(nearest_edge2);
  return -nearest_edge;
}

bool convex_polygon_margin_at_least(const std::vector<Eigen::Vector2d>& polygon,
                                    const Eigen::Vector2d& q, double m) {
  // (a margin of 0 or less, or fewer than three corners: the whole measure)
  const size_t n = polygon.size();
  if (!(m > 0) || n < 3) {
    return convex_polygon_margin(polygon, q) >= m;
  }
  // every edge's line at least m from q on its inner side (and some edge with a line: else the
  // polygon is a point within rounding, no margin)
  bool lined = false;
  for (size_t k = 0; k < n; ++k) {
    double left;
    if (edge_line_distance(polygon[k], polygon[k + 1 < n ? k + 1 : 0], q, left)) {
      if (!(left >= m)) {
        return false;
      }
      lined = true;
    }
  }
  return lined;
}

}  // namespace plinth

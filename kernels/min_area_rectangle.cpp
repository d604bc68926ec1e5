// SPDX-License-Identifier: GPL-3.0-or-later
#include "kernels/min_area_rectangle.h"

#include <limits>

namespace plinth {

Rectangle2d min_area_rectangle(const std::vector<Eigen::Vector2d>& hull) {
  Rectangle2d best;
  if (hull.empty()) {
    return best;
  }
  if (hull.size() == 1) {
    best.center = hull[0];
    return best;
  }
  double best_area = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < hull.size(); ++i) {
    // the frame of edge i
    const Eigen::Vector2d edge = hull[(i + 1) % hull.size()] - hull[i];
    if (edge.norm() == 0) {
      continue;
    }
    const Eigen::Vector2d u = edge.normalized();
    const Eigen::Vector2d v(-u.y(), u.x());

    // the hull's extent in that frame
    double u_lo = std::numeric_limits<double>::infinity(), u_hi = -u_lo;
    double v_lo = u_lo, v_hi = -u_lo;
    for (const Eigen::Vector2d& p : hull) {
      u_lo = std::min(u_lo, p.dot(u));
      u_hi = std::max(u_hi, p.dot(u));
      v_lo = std::min(v_lo, p.dot(v));
      v_hi = std::max(v_hi, p.dot(v));
    }
    const double area = (u_hi - u_lo) * (v_hi - v_lo);
    if (area < best_area) {
      best_area = area;
      best.axis = u;
      best.size = {u_hi - u_lo, v_hi - v_lo};
      best.center = 0.5 * (u_lo + u_hi) * u + 0.5 * (v_lo + v_hi) * v;
    }
  }
  return best;
}

}  // namespace plinth

// SPDX-License-Identifier: GPL-3.0-or-later
#include "kernels/convex_hull_2d.h"

#include <algorithm>
#include <array>
#include <limits>

#include "kernels/cross_2d.h"

namespace plinth {
namespace {

double cross(const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return cross_2d(a - o, b - o);
}

}  // namespace

void drop_inner_points(std::vector<Eigen::Vector2d>& p) {
  if (p.size() < 9) {
    return;  // (too few to gain)
  }
  // the extremes: lowest x, lowest x - y... in counter-clockwise order round the polygon
  const std::array<Eigen::Vector2d, 8> directions = {
      Eigen::Vector2d(0, -1), Eigen::Vector2d(1, -1), Eigen::Vector2d(1, 0),
      Eigen::Vector2d(1, 1),  Eigen::Vector2d(0, 1),  Eigen::Vector2d(-1, 1),
      Eigen::Vector2d(-1, 0), Eigen::Vector2d(-1, -1)};
  std::array<size_t, 8> extreme{};
  std::array<double, 8> best;
  best.fill(-std::numeric_limits<double>::infinity());
  for (size_t i = 0; i < p.size(); ++i) {
    for (size_t d = 0; d < 8; ++d) {
      const double s = directions[d].dot(p[i]);
      if (s > best[d]) {
        best[d] = s;
        extreme[d] = i;
      }
    }
  }
  // the polygon's edges (repeated corners give none)
  std::array<Eigen::Vector2d, 8> corner;
  size_t n = 0;
  for (size_t d = 0; d < 8; ++d) {
    const Eigen::Vector2d& q = p[extreme[d]];
    if (n == 0 || q != corner[n - 1]) {
      corner[n++] = q;
    }
  }
  while (n > 1 && corner[n - 1] == corner[0]) {
    --n;
  }
  if (n < 3) {
    return;
  }
  // (inside by more than a margin relative to the points' extent, so that rounding in the
  // cross products keeps every point that may be a corner)
  const double extent = std::max(best[2] + best[6], best[4] + best[0]);
  const double margin = 1e-9 * extent * extent;
  const auto inside = [&](const Eigen::Vector2d& q) {
    for (size_t k = 0; k < n; ++k) {
      if (cross_2d(corner[(k + 1) % n] - corner[k], q - corner[k]) <= margin) {
        return false;
      }
    }
    return true;
  };
  p.erase(std::remove_if(p.begin(), p.end(), inside), p.end());
}

std::vector<Eigen::Vector2d> convex_hull_2d(std::vector<Eigen::Vector2d> p) {
  // sort by x then y and drop duplicates
  std::sort(p.begin(), p.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() != b.x() ? a.x() < b.x() : a.y() < b.y();
  });
  p.erase(std::unique(p.begin(), p.end()), p.end());
  if (p.size() < 3) {
    return p;
  }

  // lower chain left to right, then upper chain right to left, turning left only
  std::vector<Eigen::Vector2d> hull(2 * p.size());
  size_t k = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], p[i]) <= 0) {
      --k;
    }
    hull[k++] = p[i];
  }
  for (size_t i = p.size() - 1, lower = k + 1; i-- > 0;) {
    while (k >= lower && cross(hull[k - 2], hull[k - 1], p[i]) <= 0) {
      --k;
    }
    hull[k++] = p[i];
  }
  hull.resize(k - 1);  // the last point repeats the first
  return hull;
}

double polygon_area(const std::vector<Eigen::Vector2d>& q) {
  double twice = 0;
  for (size_t i = 0; i < q.size(); ++i) {
    const Eigen::Vector2d& a = q[i];
    const Eigen::Vector2d& b = q[(i + 1) % q.size()];
    twice += a.x() * b.y() - a.y() * b.x();
  }
  return 0.5 * twice;
}

}  // namespace plinth

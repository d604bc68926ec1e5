// SPDX-License-Identifier: GPL-3.0-or-later
#include "kernels/settle_support.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>

#include "kernels/convex_hull_2d.h"
#include "kernels/polygon_margin.h"
#include "kernels/upper_hull_facet.h"

namespace plinth {
namespace {

// the points within tolerance of the deepest
SettledSupport deepest(std::span<const Eigen::Vector3d> points, double tolerance, bool over) {
  double h_max = -std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3d& p : points) {
    h_max = std::max(h_max, p.z());
  }
  SettledSupport s;
  s.over = over;
  for (size_t k = 0; k < points.size(); ++k) {
    if (points[k].z() >= h_max - tolerance) {
      s.points.push_back(int32_t(k));
    }
  }
  return s;
}

}  // namespace

SettledSupport settle_support(std::span<const Eigen::Vector3d> points, const Eigen::Vector2d& g,
                              double tolerance, double max_rock) {
  if (points.empty()) {
    return {};
  }
  // one height within tolerance: the whole set at tilt 0
  double h_min = std::numeric_limits<double>::infinity(), h_max = -h_min;
  for (const Eigen::Vector3d& p : points) {
    h_min = std::min(h_min, p.z());
    h_max = std::max(h_max, p.z());
  }
  if (h_max - h_min <= tolerance) {
    return deepest(points, tolerance, true);
  }

  // the upper hull's facet above g (none: g beyond the points' hull, or the points on a line)
  const std::optional<UpperFacet> facet = upper_hull_facet(points, g);
  if (!facet) {
    return deepest(points, tolerance, false);
  }
  const Eigen::Vector3d& a = points[size_t(facet->corners[0])];
  const Eigen::Vector3d& n = facet->normal;
  // the rest plane: every point whose depth comes within tolerance of it there
  SettledSupport s;
  s.over = true;
  s.tilt = std::acos(std::min(1.0, n.z()));
  std::vector<double> above(points.size());
  std::vector<char> in(points.size(), 0);
  for (size_t k = 0; k < points.size(); ++k) {
    const Eigen::Vector3d& p = points[k];
    above[k] = a.z() - (n.x() * (p.x() - a.x()) + n.y() * (p.y() - a.y())) / n.z() - p.z();
    in[k] = above[k] <= tolerance ? 1 : 0;
  }
  // and the points it meets when rocking by at most max_rock off the support's edge: a
  // scanned rim a hair off the plane catches it at once
  const double rock = std::tan(max_rock);
  for (int pass = 0; pass < 4 && rock > 0; ++pass) {
    std::vector<Eigen::Vector2d> support;
    for (size_t k = 0; k < points.size(); ++k) {
      if (in[k]) {
        support.push_back(points[k].head<2>());
      }
    }
    drop_inner_points(support);  // (samples over an area: most lie inside)
    const std::vector<Eigen::Vector2d> hull = convex_hull_2d(std::move(support));
    bool grew = false;
    for (size_t k = 0; k < points.size(); ++k) {
      if (!in[k]) {
        const double d = std::max(0.0, -convex_polygon_margin(hull, points[k].head<2>()));
        if (above[k] <= tolerance + d * rock) {
          in[k] = 1;
          grew = true;
        }
      }
    }
    if (!grew) {
      break;
    }
  }
  for (size_t k = 0; k < points.size(); ++k) {
    if (in[k]) {
      s.points.push_back(int32_t(k));
    }
  }
  return s;
}

}  // namespace plinth

// SPDX-License-Identifier: GPL-3.0-or-later
#include "kernels/settle_support.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>

#include "kernels/convex_hull_2d.h"
#include "kernels/convex_hull_3d.h"
#include "kernels/polygon_margin.h"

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

// whether g lies in the triangle abc (projected on xy), edges included
bool in_triangle(const Eigen::Vector2d& g, const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                 const Eigen::Vector2d& c) {
  const auto cross = [](const Eigen::Vector2d& u, const Eigen::Vector2d& v) {
    return u.x() * v.y() - u.y() * v.x();
  };
  const double d1 = cross(b - a, g - a), d2 = cross(c - b, g - b), d3 = cross(a - c, g - c);
  const bool neg = d1 < 0 || d2 < 0 || d3<0, pos = d1> 0 || d2 > 0 || d3 > 0;
  return !(neg && pos);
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

  // the upper hull's facet above g
  MatX3d P(Eigen::Index(points.size()), 3);
  for (size_t k = 0; k < points.size(); ++k) {
    P.row(Eigen::Index(k)) = points[k].transpose();
  }
  MatX3i H = convex_hull_3d(P);
  const bool coplanar = H.rows() == 0;
  if (coplanar) {
    // all on one tilted plane (or line): that plane through three points spanning it, if any
    const Eigen::Index a = 0;
    Eigen::Index b = 0;
    for (Eigen::Index k = 1; k < P.rows(); ++k) {
      if ((P.row(k) - P.row(a)).head<2>().norm() > (P.row(b) - P.row(a)).head<2>().norm()) {
        b = k;
      }
    }
    Eigen::Index c = -1;
    double best = 0;
    for (Eigen::Index k = 0; k < P.rows(); ++k) {
      const Eigen::Vector2d u = (P.row(b) - P.row(a)).head<2>(),
                            v = (P.row(k) - P.row(a)).head<2>();
      const double area = std::abs(u.x() * v.y() - u.y() * v.x());
      if (area > best) {
        best = area;
        c = k;
      }
    }
    if (c < 0) {
      return deepest(points, tolerance, false);
    }
    // both windings, so that one triangle faces up
    H.resize(2, 3);
    H << int32_t(a), int32_t(b), int32_t(c), int32_t(a), int32_t(c), int32_t(b);
    const std::vector<Eigen::Vector2d> hull = [&] {
      std::vector<Eigen::Vector2d> xy;
      for (const Eigen::Vector3d& p : points) {
        xy.push_back(p.head<2>());
      }
      return convex_hull_2d(std::move(xy));
    }();
    if (convex_polygon_margin(hull, g) < 0) {
      return deepest(points, tolerance, false);
    }
  }
  for (Eigen::Index t = 0; t < H.rows(); ++t) {
    const Eigen::Vector3d a = P.row(H(t, 0)), b = P.row(H(t, 1)), c = P.row(H(t, 2));
    const Eigen::Vector3d n = (b - a).cross(c - a).normalized();
    if (!(n.z() > 1e-9) || (!coplanar && !in_triangle(g, a.head<2>(), b.head<2>(), c.head<2>()))) {
      continue;
    }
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
  // g beyond the points' hull (or the points on one line)
  return deepest(points, tolerance, false);
}

}  // namespace plinth

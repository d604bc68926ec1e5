// SPDX-License-Identifier: GPL-3.0-or-later
#include "kernels/upper_hull_facet.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "kernels/convex_hull_2d.h"
#include "kernels/convex_hull_3d.h"
#include "kernels/cross_2d.h"
#include "kernels/polygon_margin.h"

namespace plinth {
namespace {

// g's barycentric coordinates in the triangle abc (projected on xy); zero area gives NaNs
Eigen::Vector3d barycentric(const Eigen::Vector2d& g, const Eigen::Vector2d& a,
                            const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
  const double d = cross_2d(b - a, c - a);
  const double wa = cross_2d(b - g, c - g) / d;
  const double wb = cross_2d(c - g, a - g) / d;
  return {wa, wb, 1.0 - wa - wb};
}

// the upward unit normal of the triangle's plane, and its height at g
UpperFacet facet_of(std::span<const Eigen::Vector3d> p, const std::array<int32_t, 3>& t,
                    const Eigen::Vector2d& g) {
  UpperFacet f;
  f.corners = t;
  const Eigen::Vector3d& a = p[size_t(t[0])];
  Eigen::Vector3d n = (p[size_t(t[1])] - a).cross(p[size_t(t[2])] - a);
  if (n.z() < 0) {
    n = -n;
  }
  f.normal = n.normalized();
  f.height =
      a.z() - (f.normal.x() * (g.x() - a.x()) + f.normal.y() * (g.y() - a.y())) / f.normal.z();
  return f;
}

// the facet above g of the 3D hull (the steps' fallback), or `last` when the hull has none
UpperFacet facet_by_hull(std::span<const Eigen::Vector3d> p, const Eigen::Vector2d& g,
                         const UpperFacet& last) {
  MatX3d P(Eigen::Index(p.size()), 3);
  for (size_t k = 0; k < p.size(); ++k) {
    P.row(Eigen::Index(k)) = p[k].transpose();
  }
  const MatX3i H = convex_hull_3d(P);
  for (Eigen::Index r = 0; r < H.rows(); ++r) {
    const std::array<int32_t, 3> t{H(r, 0), H(r, 1), H(r, 2)};
    const Eigen::Vector3d n =
        (p[size_t(t[1])] - p[size_t(t[0])]).cross(p[size_t(t[2])] - p[size_t(t[0])]);
    if (!(n.normalized().z() > 1e-9)) {
      continue;
    }
    const Eigen::Vector3d w = barycentric(g, p[size_t(t[0])].head<2>(), p[size_t(t[1])].head<2>(),
                                          p[size_t(t[2])].head<2>());
    if (w.minCoeff() >= -1e-12) {
      return facet_of(p, t, g);
    }
  }
  return last;
}

}  // namespace

std::optional<UpperFacet> upper_hull_facet(std::span<const Eigen::Vector3d> points,
                                           const Eigen::Vector2d& g, int max_steps) {
  // g within the points' (x, y) hull, which must have area
  std::vector<Eigen::Vector2d> xy;
  xy.reserve(points.size());
  double z_lo = std::numeric_limits<double>::infinity(), z_hi = -z_lo;
  for (const Eigen::Vector3d& p : points) {
    xy.push_back(p.head<2>());
    z_lo = std::min(z_lo, p.z());
    z_hi = std::max(z_hi, p.z());
  }
  const std::vector<Eigen::Vector2d> hull = convex_hull_2d(xy);
  if (hull.size() < 3 || convex_polygon_margin(hull, g) < 0) {
    return std::nullopt;
  }
  Eigen::AlignedBox2d box;
  for (const Eigen::Vector2d& q : hull) {
    box.extend(q);
  }
  const double eps = 1e-12 * std::max(box.diagonal().norm(), z_hi - z_lo);

  // the first triangle: the hull's fan triangle holding g, its corners the highest points
  // there
  auto index_of = [&](const Eigen::Vector2d& q) {
    int32_t best = -1;
    for (size_t k = 0; k < points.size(); ++k) {
      if (xy[k] == q && (best < 0 || points[k].z() > points[size_t(best)].z())) {
        best = int32_t(k);
      }
    }
    return best;
  };
  size_t fan = 1;
  double fan_w = -std::numeric_limits<double>::infinity();
  for (size_t i = 1; i + 1 < hull.size(); ++i) {
    const double w = barycentric(g, hull[0], hull[i], hull[i + 1]).minCoeff();
    if (w > fan_w) {
      fan_w = w;
      fan = i;
    }
  }
  std::array<int32_t, 3> t{index_of(hull[0]), index_of(hull[fan]), index_of(hull[fan + 1])};
  if (std::min({t[0], t[1], t[2]}) < 0) {
    return std::nullopt;  // (only a non-finite point loses its place in the hull)
  }

  // steps: the point farthest above the plane replaces the corner that keeps g inside
  UpperFacet f = facet_of(points, t, g);
  for (int step = 0;; ++step) {
    const Eigen::Vector3d& a = points[size_t(t[0])];
    int32_t far = -1;
    double far_above = eps;
    for (size_t k = 0; k < points.size(); ++k) {
      const double above = f.normal.dot(points[k] - a);
      if (above > far_above) {
        far_above = above;
        far = int32_t(k);
      }
    }
    if (far < 0) {
      return f;
    }
    if (step == max_steps) {
      return facet_by_hull(points, g, f);
    }
    // of the three triangles with `far` in a corner's place, one holds g (the line from far
    // through g leaves abc across an edge): the one giving far the most weight
    int replace = -1;
    double replace_w = -std::numeric_limits<double>::infinity();
    for (int c = 0; c < 3; ++c) {
      std::array<int32_t, 3> u = t;
      u[size_t(c)] = far;
      const Eigen::Vector3d w =
          barycentric(g, points[size_t(u[0])].head<2>(), points[size_t(u[1])].head<2>(),
                      points[size_t(u[2])].head<2>());
      if (w.allFinite() && w.minCoeff() >= -1e-12 && w[c] > replace_w) {
        replace_w = w[c];
        replace = c;
      }
    }
    if (replace < 0) {
      return facet_by_hull(points, g, f);
    }
    t[size_t(replace)] = far;
    f = facet_of(points, t, g);
  }
}

}  // namespace plinth

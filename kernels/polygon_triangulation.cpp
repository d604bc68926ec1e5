// SPDX-License-Identifier: GPL-3.0-or-later
#include "kernels/polygon_triangulation.h"

#include <Eigen/Geometry>

#include "kernels/cross_2d.h"

namespace plinth {
namespace {

double cross2(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
  return cross_2d(b - a, c - a);
}

}  // namespace

void triangulate_polygon(const MatX3d& V, std::span<const int32_t> loop,
                         std::vector<std::array<int32_t, 3>>& out) {
  const size_t n = loop.size();
  if (n < 3) {
    return;
  }
  if (n == 3) {
    out.push_back({loop[0], loop[1], loop[2]});
    return;
  }

  // Newell normal and a 2D frame in its plane
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d p = V.row(loop[i]).transpose();
    const Eigen::Vector3d q = V.row(loop[(i + 1) % n]).transpose();
    normal += p.cross(q);
  }
  if (normal.norm() == 0.0) {
    normal = Eigen::Vector3d::UnitZ();
  }
  normal.normalize();
  const Eigen::Vector3d u = normal.unitOrthogonal();
  const Eigen::Vector3d w = normal.cross(u);

  // project the loop; the Newell normal makes the projection counter-clockwise
  std::vector<Eigen::Vector2d> p2(n);
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d p = V.row(loop[i]).transpose();
    p2[i] = {p.dot(u), p.dot(w)};
  }

  // clip ears: a convex corner with no other remaining vertex inside its triangle
  std::vector<size_t> ring(n);
  for (size_t i = 0; i < n; ++i) {
    ring[i] = i;
  }
  size_t guard = 0;
  size_t i = 0;
  while (ring.size() > 3 && guard < ring.size()) {
    const size_t m = ring.size();
    const size_t ia = ring[(i + m - 1) % m];
    const size_t ib = ring[i % m];
    const size_t ic = ring[(i + 1) % m];
    bool ear = cross2(p2[ia], p2[ib], p2[ic]) > 0.0;
    for (size_t k = 0; ear && k < m; ++k) {
      const size_t j = ring[k];
      if (j == ia || j == ib || j == ic) {
        continue;
      }
      ear = !(cross2(p2[ia], p2[ib], p2[j]) >= 0.0 && cross2(p2[ib], p2[ic], p2[j]) >= 0.0 &&
              cross2(p2[ic], p2[ia], p2[j]) >= 0.0);
    }
    if (ear) {
      out.push_back({loop[ia], loop[ib], loop[ic]});
      ring.erase(ring.begin() + static_cast<std::ptrdiff_t>(i % m));
      guard = 0;
      i = i % ring.size();
    } else {
      ++i;
      ++guard;
    }
  }

  // what is left (a triangle, or a ring with no ear) becomes a fan
  for (size_t k = 1; k + 1 < ring.size(); ++k) {
    out.push_back({loop[ring[0]], loop[ring[k]], loop[ring[k + 1]]});
  }
}

}  // namespace plinth

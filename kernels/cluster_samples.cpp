// SPDX-License-Identifier: GPL-3.0-or-later
#include "kernels/cluster_samples.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <unordered_map>
#include <unordered_set>

namespace plinth {

std::vector<SurfaceSample> cluster_samples(const MatX3d& V, const MatX3i& F,
                                           std::span<const int32_t> faces, const PlaneFrame& plane,
                                           double spacing, size_t max_boundary, double inset) {
  if (!(spacing > 0)) {
    throw std::invalid_argument("cluster_samples: spacing must be positive");
  }
  auto to_plane = [&](int32_t v) {
    const Eigen::Vector3d d = V.row(v).transpose() - plane.origin;
    return Eigen::Vector3d(d.dot(plane.u), d.dot(plane.w), d.dot(plane.n));
  };
  std::vector<SurfaceSample> out;

  // boundary vertices: ends of edges that one listed face uses, in first-seen order
  std::unordered_map<uint64_t, int> edge_uses;
  edge_uses.reserve(3 * faces.size());
  auto edge_key = [](int32_t a, int32_t b) {
    return (uint64_t(uint32_t(std::min(a, b))) << 32) | uint32_t(std::max(a, b));
  };
  for (const int32_t f : faces) {
    for (int k = 0; k < 3; ++k) {
      ++edge_uses[edge_key(F(f, k), F(f, (k + 1) % 3))];
    }
  }
  std::vector<int32_t> boundary;
  std::unordered_set<int32_t> seen;
  for (const int32_t f : faces) {
    for (int k = 0; k < 3; ++k) {
      const int32_t a = F(f, k), b = F(f, (k + 1) % 3);
      if (edge_uses[edge_key(a, b)] != 1) {
        continue;
      }
      for (const int32_t v : {a, b}) {
        if (seen.insert(v).second) {
          boundary.push_back(v);
        }
      }
    }
  }
  const size_t stride =
      max_boundary == 0 ? boundary.size() + 1 : (boundary.size() + max_boundary - 1) / max_boundary;
  for (size_t k = 0; k < boundary.size() && max_boundary > 0; k += std::max<size_t>(stride, 1)) {
    const Eigen::Vector3d q = to_plane(boundary[k]);
    Eigen::Vector2d uw = q.head<2>();
    const double r = uw.norm();
    if (r > 0) {
      uw *= std::max(0.0, r - inset) / r;
    }
    out.push_back({uw, q.z()});
  }

  // grid points inside each face's projection, each grid cell once
  std::unordered_set<uint64_t> taken;
  for (const int32_t f : faces) {
    const Eigen::Vector3d a = to_plane(F(f, 0)), b = to_plane(F(f, 1)), c = to_plane(F(f, 2));
    const double area2 = (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
    if (!(std::abs(area2) > 1e-18)) {
      continue;
    }
    // the grid nodes of the face's bounding box
    const double lo_u = std::min({a.x(), b.x(), c.x()}), hi_u = std::max({a.x(), b.x(), c.x()});
    const double lo_w = std::min({a.y(), b.y(), c.y()}), hi_w = std::max({a.y(), b.y(), c.y()});
    const int64_t i0 = int64_t(std::ceil(lo_u / spacing)), i1 = int64_t(std::floor(hi_u / spacing));
    const int64_t j0 = int64_t(std::ceil(lo_w / spacing)), j1 = int64_t(std::floor(hi_w / spacing));
    for (int64_t i = i0; i <= i1; ++i) {
      for (int64_t j = j0; j <= j1; ++j) {
        // barycentric coordinates of the node in the projected face
        const double x = double(i) * spacing, y = double(j) * spacing;
        const double l1 = ((x - a.x()) * (c.y() - a.y()) - (y - a.y()) * (c.x() - a.x())) / area2;
        const double l2 = ((b.x() - a.x()) * (y - a.y()) - (b.y() - a.y()) * (x - a.x())) / area2;
        const double l0 = 1.0 - l1 - l2;
        if (l0 < -1e-9 || l1 < -1e-9 || l2 < -1e-9) {  // nodes on edges count
          continue;
        }
        const uint64_t key = (uint64_t(uint32_t(int32_t(i))) << 32) | uint32_t(int32_t(j));
        if (!taken.insert(key).second) {
          continue;
        }
        out.push_back({Eigen::Vector2d(x, y), l0 * a.z() + l1 * b.z() + l2 * c.z()});
      }
    }
  }
  return out;
}

}  // namespace plinth

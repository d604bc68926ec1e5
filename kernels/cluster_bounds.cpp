// SPDX-License-Identifier: GPL-3.0-or-later
#include "kernels/cluster_bounds.h"

#include <algorithm>
#include <cmath>

#include "kernels/plane_fit.h"

namespace plinth {

ClusterBounds measure_cluster_bounds(const MatX3d& V, const MatX3i& F,
                                     const std::vector<int32_t>& face_cluster) {
  ClusterBounds out;
  const int32_t n =
      face_cluster.empty() ? 0 : *std::max_element(face_cluster.begin(), face_cluster.end()) + 1;
  out.clusters = n;

  // members of each cluster, and the area moments of each
  std::vector<std::vector<int32_t>> members(static_cast<size_t>(n));
  for (int32_t f = 0; f < F.rows(); ++f) {
    members[size_t(face_cluster[size_t(f)])].push_back(f);
  }
  for (const std::vector<int32_t>& faces : members) {
    const PlaneFit plane = fit_plane(V, F, faces);
    if (plane.area <= 0) {
      continue;
    }
    const Eigen::Vector3d& normal = plane.normal;
    const Eigen::Vector3d& o = plane.centroid;

    // spread of the vertices along it, and the faces' angles to it
    double lo = INFINITY, hi = -INFINITY;
    for (int32_t f : faces) {
      for (int k = 0; k < 3; ++k) {
        const double h = normal.dot(V.row(F(f, k)).transpose() - o);
        lo = std::min(lo, h);
        hi = std::max(hi, h);
      }
      const Eigen::Vector3d a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
      const Eigen::Vector3d cr = (b - a).cross(c - a);
      if (cr.norm() > 0) {
        const Eigen::Vector3d nf = cr.normalized();
        out.max_angle =
            std::max(out.max_angle, std::atan2(normal.cross(nf).norm(), normal.dot(nf)));
      }
    }
    out.max_slab = std::max(out.max_slab, hi - lo);
  }
  return out;
}

}  // namespace plinth

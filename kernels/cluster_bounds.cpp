// SPDX-License-Identifier: GPL-3.0-or-later
#include "kernels/cluster_bounds.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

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
  const Eigen::RowVector3d o = 0.5 * (V.colwise().minCoeff() + V.colwise().maxCoeff());
  for (const std::vector<int32_t>& faces : members) {
    double area = 0;
    Eigen::Vector3d m1 = Eigen::Vector3d::Zero(), ns = Eigen::Vector3d::Zero();
    Eigen::Matrix3d m2 = Eigen::Matrix3d::Zero();
    for (int32_t f : faces) {
      const Eigen::Vector3d a = (V.row(F(f, 0)) - o).transpose();
      const Eigen::Vector3d b = (V.row(F(f, 1)) - o).transpose();
      const Eigen::Vector3d c = (V.row(F(f, 2)) - o).transpose();
      const Eigen::Vector3d cr = (b - a).cross(c - a);
      const double A = 0.5 * cr.norm();
      const Eigen::Vector3d s = a + b + c;
      area += A;
      m1 += A * s / 3;
      m2 +=
          A / 12 * (a * a.transpose() + b * b.transpose() + c * c.transpose() + s * s.transpose());
      ns += 0.5 * cr;
    }
    if (area <= 0) {
      continue;
    }

    // the fitted plane's normal
    const Eigen::Vector3d c0 = m1 / area;
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(m2 / area - c0 * c0.transpose());
    Eigen::Vector3d normal = eig.eigenvectors().col(0);
    if (normal.dot(ns) < 0) {
      normal = -normal;
    }

    // spread of the vertices along it, and the faces' angles to it
    double lo = INFINITY, hi = -INFINITY;
    for (int32_t f : faces) {
      for (int k = 0; k < 3; ++k) {
        const double h = normal.dot((V.row(F(f, k)) - o).transpose());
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

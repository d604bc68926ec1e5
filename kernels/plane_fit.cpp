// SPDX-License-Identifier: GPL-3.0-or-later
#include "kernels/plane_fit.h"

#include <Eigen/Eigenvalues>

namespace plinth {

PlaneFit fit_plane(const MatX3d& V, const MatX3i& F, std::span<const int32_t> faces) {
  PlaneFit out;
  if (faces.empty()) {
    return out;
  }

  // area moments about the first vertex (for precision far from the origin)
  const Eigen::Vector3d o = V.row(F(faces[0], 0)).transpose();
  Eigen::Vector3d m1 = Eigen::Vector3d::Zero(), ns = Eigen::Vector3d::Zero();
  Eigen::Matrix3d m2 = Eigen::Matrix3d::Zero();
  for (int32_t f : faces) {
    const Eigen::Vector3d a = V.row(F(f, 0)).transpose() - o;
    const Eigen::Vector3d b = V.row(F(f, 1)).transpose() - o;
    const Eigen::Vector3d c = V.row(F(f, 2)).transpose() - o;
    const Eigen::Vector3d cross = (b - a).cross(c - a);
    const double A = 0.5 * cross.norm();
    const Eigen::Vector3d s = a + b + c;
    out.area += A;
    m1 += A * s / 3.0;
    m2 +=
        A / 12.0 * (a * a.transpose() + b * b.transpose() + c * c.transpose() + s * s.transpose());
    ns += 0.5 * cross;
  }
  if (out.area <= 0) {
    out.normal = ns.norm() > 0 ? Eigen::Vector3d(ns.normalized()) : Eigen::Vector3d::UnitZ();
    out.centroid = o;
    return out;
  }

  // the covariance's smallest eigenvector, turned with the faces
  const Eigen::Vector3d c0 = m1 / out.area;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
  eig.computeDirect(m2 / out.area - c0 * c0.transpose());
  out.normal = eig.eigenvectors().col(0).normalized();
  if (out.normal.dot(ns) < 0) {
    out.normal = -out.normal;
  }
  out.centroid = o + c0;
  return out;
}

}  // namespace plinth

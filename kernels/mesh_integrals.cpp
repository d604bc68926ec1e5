// SPDX-License-Identifier: GPL-3.0-or-later
#include "kernels/mesh_integrals.h"

#include <Eigen/Geometry>

namespace plinth {

MeshIntegrals mesh_integrals(const MatX3d& V, const MatX3i& F) {
  MeshIntegrals out;
  out.surface_centroid.setZero();
  out.volume_centroid.setZero();
  if (F.rows() == 0) {
    return out;
  }

  // reference point: the centre of the vertices' bounding box
  const Eigen::RowVector3d o = 0.5 * (V.colwise().minCoeff() + V.colwise().maxCoeff());

  // accumulate area, area moments, tetrahedron volumes and their moments
  Eigen::Vector3d area_moment = Eigen::Vector3d::Zero();
  Eigen::Vector3d volume_moment = Eigen::Vector3d::Zero();
  double six_volume = 0.0;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d a = (V.row(F(f, 0)) - o).transpose();
    const Eigen::Vector3d b = (V.row(F(f, 1)) - o).transpose();
    const Eigen::Vector3d c = (V.row(F(f, 2)) - o).transpose();
    const double area = 0.5 * (b - a).cross(c - a).norm();
    out.area += area;
    area_moment += area * (a + b + c) / 3.0;
    const double six_v = a.dot(b.cross(c));
    six_volume += six_v;
    volume_moment += six_v * (a + b + c) / 4.0;
  }

  // normalise the moments and move back to the original frame
  out.signed_volume = six_volume / 6.0;
  out.surface_centroid = o.transpose() + (out.area > 0 ? area_moment / out.area : area_moment);
  out.volume_centroid =
      o.transpose() +
      (six_volume != 0.0 ? Eigen::Vector3d(volume_moment / six_volume) : Eigen::Vector3d::Zero());
  return out;
}

Eigen::VectorXd triangle_areas(const MatX3d& V, const MatX3i& F) {
  Eigen::VectorXd areas(F.rows());
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d a = V.row(F(f, 0)).transpose();
    const Eigen::Vector3d b = V.row(F(f, 1)).transpose();
    const Eigen::Vector3d c = V.row(F(f, 2)).transpose();
    areas[f] = 0.5 * (b - a).cross(c - a).norm();
  }
  return areas;
}

}  // namespace plinth

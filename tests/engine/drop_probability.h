// SPDX-License-Identifier: GPL-3.0-or-later
// A reference for the resting poses of an object dropped on a flat table, independent of the
// planner: the quasi-static method that trimesh's compute_stable_poses documents (after
// Goldberg et al.; trimesh itself is not packaged for Debian 12). Each convex-hull triangle
// catches the object with the probability of the solid angle it subtends at the centre of mass;
// a triangle the CoG does not project into rolls the object over the edge towards that
// projection, until one does; the probabilities of each basin add up on its resting facet.
#pragma once

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <map>
#include <vector>

#include "kernels/convex_hull_3d.h"

namespace plinth::test {

/// A resting pose: the outward normal (in the object's frame) of the hull facet it lies on, and
/// the probability of coming to rest there.
struct DropPose {
  Eigen::Vector3d n_O;
  double probability = 0;
};

/// The resting poses of points V (#V by 3, the object's vertices) with centre of mass p_OG,
/// most probable first.
inline std::vector<DropPose> drop_poses(const MatX3d& V, const Eigen::Vector3d& p_OG) {
  const MatX3i H = convex_hull_3d(V);
  const Eigen::Index n = H.rows();
  auto corner = [&](Eigen::Index t, int k) { return Eigen::Vector3d(V.row(H(t, k)).transpose()); };

  // each triangle's solid angle at the CoG (Van Oosterom and Strackee)
  std::vector<double> p(static_cast<size_t>(n));
  for (Eigen::Index t = 0; t < n; ++t) {
    const Eigen::Vector3d a = corner(t, 0) - p_OG, b = corner(t, 1) - p_OG, c = corner(t, 2) - p_OG;
    const double la = a.norm(), lb = b.norm(), lc = c.norm();
    const double num = std::abs(a.dot(b.cross(c)));
    const double den = la * lb * lc + a.dot(b) * lc + a.dot(c) * lb + b.dot(c) * la;
    p[size_t(t)] = 2.0 * std::atan2(num, den) / (4.0 * M_PI);
  }

  // the triangle across each edge
  std::map<std::pair<int32_t, int32_t>, Eigen::Index> across;
  for (Eigen::Index t = 0; t < n; ++t) {
    for (int k = 0; k < 3; ++k) {
      across[{H(t, k), H(t, (k + 1) % 3)}] = t;
    }
  }

  // where each triangle rolls: itself when the CoG projects into it, else over the edge the
  // CoG's projection lies beyond (the most violated one)
  std::vector<Eigen::Index> next(static_cast<size_t>(n));
  for (Eigen::Index t = 0; t < n; ++t) {
    const Eigen::Vector3d a = corner(t, 0), b = corner(t, 1), c = corner(t, 2);
    const Eigen::Vector3d nt = (b - a).cross(c - a).normalized();
    const Eigen::Vector3d q = p_OG - nt.dot(p_OG - a) * nt;
    int worst = -1;
    double most = -1e-12;
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d u = corner(t, k), w = corner(t, (k + 1) % 3);
      const double outside = -(w - u).cross(q - u).dot(nt) / (w - u).norm();  // > 0: beyond
      if (outside > most) {
        most = outside;
        worst = k;
      }
    }
    next[size_t(t)] = worst < 0 ? t : across.at({H(t, (worst + 1) % 3), H(t, worst)});
  }

  // follow each triangle to its sink; sum per resting facet (sinks of one plane merged)
  std::vector<DropPose> poses;
  for (Eigen::Index t = 0; t < n; ++t) {
    Eigen::Index s = t;
    for (Eigen::Index step = 0; step < n && next[size_t(s)] != s; ++step) {
      s = next[size_t(s)];
    }
    const Eigen::Vector3d ns =
        (corner(s, 1) - corner(s, 0)).cross(corner(s, 2) - corner(s, 0)).normalized();
    bool merged = false;
    for (DropPose& d : poses) {
      if (d.n_O.dot(ns) > std::cos(1e-3)) {
        d.probability += p[size_t(t)];
        merged = true;
        break;
      }
    }
    if (!merged) {
      poses.push_back({ns, p[size_t(t)]});
    }
  }
  std::sort(poses.begin(), poses.end(),
            [](const DropPose& x, const DropPose& y) { return x.probability > y.probability; });
  return poses;
}

}  // namespace plinth::test

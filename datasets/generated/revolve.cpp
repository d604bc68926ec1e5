// SPDX-License-Identifier: GPL-3.0-or-later
#include "datasets/generated/revolve.h"

#include <cmath>
#include <numbers>

namespace plinth::gen {

double ngon_area(double r, int n) { return 0.5 * n * r * r * std::sin(2.0 * std::numbers::pi / n); }

void revolve(const std::vector<Eigen::Vector2d>& profile, int n, MatX3d& V, MatX3i& F,
             std::vector<int32_t>& ring_start) {
  // one pole vertex per axis point, one ring per off-axis point
  std::vector<Eigen::Vector3d> points;
  ring_start.assign(profile.size(), -1);
  for (size_t i = 0; i < profile.size(); ++i) {
    const double r = profile[i].x();
    const double z = profile[i].y();
    ring_start[i] = int32_t(points.size());
    if (r == 0.0) {
      points.emplace_back(0.0, 0.0, z);
      continue;
    }
    for (int k = 0; k < n; ++k) {
      const double theta = (2.0 * k - 1.0) * std::numbers::pi / n;
      points.emplace_back(r * std::cos(theta), r * std::sin(theta), z);
    }
  }

  // bands between consecutive profile points: quads, or fans where one end is a pole
  std::vector<Eigen::Vector3i> tris;
  for (size_t i = 0; i + 1 < profile.size(); ++i) {
    const bool pole_a = profile[i].x() == 0.0;
    const bool pole_b = profile[i + 1].x() == 0.0;
    for (int k = 0; k < n; ++k) {
      const int k1 = (k + 1) % n;
      const int32_t a0 = ring_start[i] + (pole_a ? 0 : k);
      const int32_t a1 = ring_start[i] + (pole_a ? 0 : k1);
      const int32_t b0 = ring_start[i + 1] + (pole_b ? 0 : k);
      const int32_t b1 = ring_start[i + 1] + (pole_b ? 0 : k1);
      if (pole_a && pole_b) {
        continue;
      }
      if (pole_a) {
        tris.emplace_back(a0, b1, b0);
      } else if (pole_b) {
        tris.emplace_back(a0, a1, b0);
      } else {
        tris.emplace_back(a0, a1, b1);
        tris.emplace_back(a0, b1, b0);
      }
    }
  }

  // copy out
  V.resize(Eigen::Index(points.size()), 3);
  for (size_t p = 0; p < points.size(); ++p) {
    V.row(Eigen::Index(p)) = points[p].transpose();
  }
  F.resize(Eigen::Index(tris.size()), 3);
  for (size_t t = 0; t < tris.size(); ++t) {
    F.row(Eigen::Index(t)) = tris[t].transpose();
  }
}

}  // namespace plinth::gen

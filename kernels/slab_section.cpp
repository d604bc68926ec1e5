// SPDX-License-Identifier: GPL-3.0-or-later
#include "kernels/slab_section.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace plinth {

std::vector<double> plane_heights(const MatX3d& V, const PlaneFrame& plane) {
  std::vector<double> z(static_cast<size_t>(V.rows()));
  for (Eigen::Index v = 0; v < V.rows(); ++v) {
    z[size_t(v)] = (V.row(v).transpose() - plane.origin).dot(plane.n);
  }
  return z;
}

namespace {

// the section of the triangles f that `next_face` yields (until it yields -1), appended to out
template <class NextFace>
void section(const MatX3d& V, const MatX3i& F, const PlaneFrame& plane, double half_width,
             NextFace next_face, std::vector<Eigen::Vector2d>& out) {
  // each vertex's height over the plane; in-plane coordinates only where needed
  const Eigen::Index n = V.rows();
  const std::vector<double> z = plane_heights(V, plane);
  const auto uw = [&](size_t v) { return plane_coordinates(V, Eigen::Index(v), plane); };
  // the triangles that reach the slab: their vertices in it (each once), and where their edges
  // cross its two faces (an edge shared by two triangles adds its points twice: harmless for a
  // hull)
  std::vector<uint8_t> used(static_cast<size_t>(n), 0);
  for (Eigen::Index f = next_face(); f >= 0; f = next_face()) {
    const std::array<size_t, 3> t = {size_t(F(f, 0)), size_t(F(f, 1)), size_t(F(f, 2))};
    const double lo = std::min({z[t[0]], z[t[1]], z[t[2]]});
    const double hi = std::max({z[t[0]], z[t[1]], z[t[2]]});
    if (lo > half_width || hi < -half_width) {
      continue;
    }
    for (int k = 0; k < 3; ++k) {
      const size_t a = t[size_t(k)], b = t[size_t((k + 1) % 3)];
      if (std::abs(z[a]) <= half_width && !used[a]) {
        used[a] = 1;
        out.push_back(uw(a));
      }
      for (const double level : {-half_width, half_width}) {
        if ((z[a] - level) * (z[b] - level) < 0) {
          const double s = (level - z[a]) / (z[b] - z[a]);
          out.push_back(uw(a) + s * (uw(b) - uw(a)));
        }
      }
    }
  }
}

}  // namespace

std::vector<Eigen::Vector2d> slab_section_points(const MatX3d& V, const MatX3i& F,
                                                 const PlaneFrame& plane, double half_width) {
  std::vector<Eigen::Vector2d> out;
  Eigen::Index f = 0;
  section(
      V, F, plane, half_width, [&]() -> Eigen::Index { return f < F.rows() ? f++ : -1; }, out);
  return out;
}

void slab_section_points(const MatX3d& V, const MatX3i& F, std::span<const int32_t> faces,
                         const PlaneFrame& plane, double half_width,
                         std::vector<Eigen::Vector2d>& out) {
  size_t k = 0;
  section(
      V, F, plane, half_width,
      [&]() -> Eigen::Index { return k < faces.size() ? Eigen::Index(faces[k++]) : -1; }, out);
}

}  // namespace plinth

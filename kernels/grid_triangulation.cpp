// SPDX-License-Identifier: GPL-3.0-or-later
#include "kernels/grid_triangulation.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>

namespace plinth {

bool grid_triangle_ok(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                      const Eigen::Vector3d& p_sensor, const GridTriangulationOptions& options) {
  // every edge short enough
  const double max_edge2 = options.max_edge * options.max_edge;
  if ((a - b).squaredNorm() > max_edge2 || (b - c).squaredNorm() > max_edge2 ||
      (c - a).squaredNorm() > max_edge2) {
    return false;
  }
  // no depth jump between the corners
  const double ra = (a - p_sensor).norm();
  const double rb = (b - p_sensor).norm();
  const double rc = (c - p_sensor).norm();
  const double lo = std::min({ra, rb, rc});
  const double hi = std::max({ra, rb, rc});
  return hi - lo <= options.max_depth_jump * lo;
}

GridTriangulation grid_triangulation(const MatX3d& P, int64_t width, int64_t height,
                                     const Eigen::Vector3d& p_sensor,
                                     const GridTriangulationOptions& options) {
  GridTriangulation out;
  const int64_t n = width * height;

  // mark the finite points
  std::vector<uint8_t> valid(static_cast<size_t>(n));
  for (int64_t i = 0; i < n; ++i) {
    valid[size_t(i)] = P.row(i).allFinite() ? 1 : 0;
    out.invalid_points += 1 - valid[size_t(i)];
  }

  // cut each cell into triangles over valid corners, along the shorter diagonal
  std::vector<std::array<int64_t, 3>> tris;
  auto point = [&](int64_t i) -> Eigen::Vector3d { return P.row(i).transpose(); };
  auto try_add = [&](int64_t a, int64_t b, int64_t c) {
    if (!valid[size_t(a)] || !valid[size_t(b)] || !valid[size_t(c)]) {
      return;
    }
    if (grid_triangle_ok(point(a), point(b), point(c), p_sensor, options)) {
      tris.push_back({a, b, c});
    } else {
      ++out.dropped_cells;
    }
  };
  for (int64_t r = 0; r + 1 < height; ++r) {
    for (int64_t col = 0; col + 1 < width; ++col) {
      // corners: 00 top-left, 01 top-right, 10 bottom-left, 11 bottom-right (image rows go down)
      const int64_t i00 = r * width + col;
      const int64_t i01 = i00 + 1;
      const int64_t i10 = i00 + width;
      const int64_t i11 = i10 + 1;
      const int corners =
          valid[size_t(i00)] + valid[size_t(i01)] + valid[size_t(i10)] + valid[size_t(i11)];
      if (corners < 3) {
        continue;
      }
      bool split_00_11 = true;
      if (corners == 4) {
        split_00_11 =
            (point(i00) - point(i11)).squaredNorm() <= (point(i01) - point(i10)).squaredNorm();
      } else {
        split_00_11 = !valid[size_t(i00)] || !valid[size_t(i11)] ? false : true;
      }
      // winding 00 -> 10 -> 11 faces a camera looking along +z with image y down
      if (split_00_11) {
        try_add(i00, i10, i11);
        try_add(i00, i11, i01);
      } else {
        try_add(i00, i10, i01);
        try_add(i01, i10, i11);
      }
    }
  }

  // keep only the points some triangle uses, in grid order
  std::vector<int32_t> remap(static_cast<size_t>(n), -1);
  for (const auto& t : tris) {
    for (int64_t i : t) {
      remap[size_t(i)] = 0;
    }
  }
  int32_t used = 0;
  for (int64_t i = 0; i < n; ++i) {
    if (remap[size_t(i)] == 0) {
      remap[size_t(i)] = used++;
      out.source.push_back(i);
    }
  }
  out.V.resize(used, 3);
  for (int32_t k = 0; k < used; ++k) {
    out.V.row(k) = P.row(out.source[size_t(k)]);
  }
  out.F.resize(static_cast<Eigen::Index>(tris.size()), 3);
  for (size_t t = 0; t < tris.size(); ++t) {
    for (int k = 0; k < 3; ++k) {
      out.F(static_cast<Eigen::Index>(t), k) = remap[size_t(tris[t][size_t(k)])];
    }
  }
  return out;
}

}  // namespace plinth

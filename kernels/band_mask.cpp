// SPDX-License-Identifier: GPL-3.0-or-later
#include "kernels/band_mask.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "kernels/slab_section.h"

namespace plinth {

BandMask band_mask(const MatX3d& V, const MatX3i& F, const PlaneFrame& plane, double lo, double hi,
                   int max_cells) {
  BandMask mask;
  if (!(lo <= hi) || max_cells < 1) {
    return mask;
  }
  // each vertex's height over the plane
  const std::vector<double> z = plane_heights(V, plane);
  const auto uw = [&](size_t v) { return plane_coordinates(V, Eigen::Index(v), plane); };

  // each triangle reaching the band: the box of its part there (its vertices in the band, its
  // edges' crossings of the two levels)
  std::vector<Eigen::AlignedBox2d> parts;
  Eigen::AlignedBox2d extent;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const std::array<size_t, 3> t = {size_t(F(f, 0)), size_t(F(f, 1)), size_t(F(f, 2))};
    if (std::min({z[t[0]], z[t[1]], z[t[2]]}) > hi || std::max({z[t[0]], z[t[1]], z[t[2]]}) < lo) {
      continue;
    }
    Eigen::AlignedBox2d part;
    for (int k = 0; k < 3; ++k) {
      const size_t a = t[size_t(k)], b = t[size_t((k + 1) % 3)];
      if (z[a] >= lo && z[a] <= hi) {
        part.extend(uw(a));
      }
      for (const double level : {lo, hi}) {
        if ((z[a] - level) * (z[b] - level) < 0) {
          const double s = (level - z[a]) / (z[b] - z[a]);
          part.extend(uw(a) + s * (uw(b) - uw(a)));
        }
      }
    }
    if (!part.isEmpty()) {
      parts.push_back(part);
      extent.extend(part);
    }
  }
  if (parts.empty()) {
    return mask;
  }

  // the grid over the parts' extent: square cells, max_cells along its longer side (and one
  // more, so that its far edge falls inside)
  const Eigen::Vector2d size = extent.sizes();
  const double cell = std::max(size.maxCoeff() / double(max_cells), 1e-9);
  mask.lo_ = extent.min();
  mask.inv_cell_ = 1.0 / cell;
  mask.nu_ = int(std::floor(size.x() / cell)) + 1;
  mask.nw_ = int(std::floor(size.y() / cell)) + 1;
  mask.marks_.assign(size_t(mask.nu_) * size_t(mask.nw_), 0);

  // each part's cells marked
  const auto index = [&](double x, double origin, int cells) {
    return std::clamp(int(std::floor((x - origin) * mask.inv_cell_)), 0, cells - 1);
  };
  for (const Eigen::AlignedBox2d& part : parts) {
    const int u0 = index(part.min().x(), mask.lo_.x(), mask.nu_);
    const int u1 = index(part.max().x(), mask.lo_.x(), mask.nu_);
    const int w0 = index(part.min().y(), mask.lo_.y(), mask.nw_);
    const int w1 = index(part.max().y(), mask.lo_.y(), mask.nw_);
    for (int i = u0; i <= u1; ++i) {
      std::fill_n(mask.marks_.begin() + ptrdiff_t(size_t(i) * size_t(mask.nw_) + size_t(w0)),
                  w1 - w0 + 1, uint8_t(1));
    }
  }
  mask.marked_cells_ = std::count(mask.marks_.begin(), mask.marks_.end(), uint8_t(1));
  return mask;
}

}  // namespace plinth

// SPDX-License-Identifier: GPL-3.0-or-later
#include "kernels/support_raster.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "kernels/cross_2d.h"
#include "kernels/polygon_margin.h"

namespace plinth {
namespace {

// whether the triangle abc (seen along the normal; possibly a segment, a face seen edge-on)
// overlaps the box [lo, hi] (widened by `slack`): no separating axis among the box's two and
// the triangle's three edge normals
bool overlaps(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c,
              const Eigen::Vector2d& lo, const Eigen::Vector2d& hi, double slack) {
  const Eigen::Vector2d centre = 0.5 * (lo + hi),
                        half = 0.5 * (hi - lo) + Eigen::Vector2d::Constant(slack);
  const Eigen::Vector2d p[3] = {a - centre, b - centre, c - centre};
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector2d e = p[(k + 1) % 3] - p[k];
    const Eigen::Vector2d m(-e.y(), e.x());
    const double r = half.x() * std::abs(m.x()) + half.y() * std::abs(m.y());
    const double s0 = m.dot(p[0]), s1 = m.dot(p[1]), s2 = m.dot(p[2]);
    if (std::min({s0, s1, s2}) > r || std::max({s0, s1, s2}) < -r) {
      return false;
    }
  }
  return true;
}

}  // namespace

std::optional<RasterHit> SupportRaster::down_hit(const Eigen::Vector2d& uw) const {
  // the cell (off the grid, or crowded: the rays decide)
  const Eigen::Vector2d g = (uw - lo_) / cell_;
  if (!(g.x() >= 0 && g.y() >= 0 && g.x() < nu_ && g.y() < nw_)) {
    return std::nullopt;
  }
  const size_t cell = size_t(int(g.x())) * size_t(nw_) + size_t(int(g.y()));
  if (!clean_[cell]) {
    return std::nullopt;
  }
  // (a cell that one face covers alone: its height)
  if (clean_[cell] == kSole) {
    const Face& f = faces_[size_t(cell_faces_[size_t(offsets_[cell])])];
    return RasterHit{f.id, f.g.dot(uw) + f.z0};
  }
  // the highest face within the slab that holds uw well inside; near an edge, a side of the
  // slab or a face at the same height, the rays decide. (Faces wholly below the highest found
  // cannot be met first: with the cell's faces highest first, the search ends at them)
  constexpr double kTol = kRasterTolerance;
  RasterHit best;
  for (int32_t k = offsets_[cell]; k < offsets_[cell + 1]; ++k) {
    const Face& f = faces_[size_t(cell_faces_[size_t(k)])];
    if (best.face >= 0 && f.z_max < best.z - kTol) {
      break;
    }
    // (seen edge-on: met only on its line)
    if (f.edge_on) {
      if (std::min({segment_distance(f.m[0], f.m[1], uw), segment_distance(f.m[1], f.m[2], uw),
                    segment_distance(f.m[2], f.m[0], uw)}) <= kTol) {
        return std::nullopt;
      }
      continue;
    }
    // the distance inside its nearest edge, and its height there
    const double lowest =
        std::min({f.m[0].dot(uw) + f.c.x(), f.m[1].dot(uw) + f.c.y(), f.m[2].dot(uw) + f.c.z()});
    if (lowest <= -kTol) {
      continue;
    }
    if (lowest < kTol) {
      return std::nullopt;
    }
    const double z = f.g.dot(uw) + f.z0;
    if (std::abs(std::abs(z) - half_width_) < kTol) {
      return std::nullopt;
    }
    if (std::abs(z) > half_width_) {
      continue;
    }
    if (best.face >= 0 && std::abs(z - best.z) < kTol) {
      return std::nullopt;
    }
    if (best.face < 0 || z > best.z) {
      best = RasterHit{f.id, z};
    }
  }
  return best;
}

int64_t SupportRaster::clean_cells() const {
  return std::count_if(clean_.begin(), clean_.end(), [](uint8_t c) { return c != 0; });
}

SupportRaster build_support_raster(const MatX3d& V, const MatX3i& F, const PlaneFrame& plane,
                                   std::span<const int32_t> extent, double half_width,
                                   int max_cells, int max_faces, double min_cell,
                                   std::span<const Eigen::Vector2d> extent_points) {
  SupportRaster r;
  r.half_width_ = half_width;
  r.offsets_.assign(1, 0);
  // every vertex in the plane's coordinates (u, w) and its height z along n
  const Eigen::Index nv = V.rows();
  std::vector<Eigen::Vector3d> uwz(static_cast<size_t>(nv));
  for (Eigen::Index v = 0; v < nv; ++v) {
    const Eigen::Vector3d d = V.row(v).transpose() - plane.origin;
    uwz[size_t(v)] = {d.dot(plane.u), d.dot(plane.w), d.dot(plane.n)};
  }

  // the faces that reach the slab (a face beyond it by a hair may still meet a ray cast in
  // single precision)
  const double reach = half_width + 2 * kRasterTolerance;
  std::vector<int32_t> slab_faces;
  for (int32_t f = 0; f < int32_t(F.rows()); ++f) {
    const double a = uwz[size_t(F(f, 0))].z(), b = uwz[size_t(F(f, 1))].z(),
                 c = uwz[size_t(F(f, 2))].z();
    if (std::max({a, b, c}) >= -reach && std::min({a, b, c}) <= reach) {
      slab_faces.push_back(f);
    }
  }

  // the grid over the extent's faces (or the slab's) seen along n, and the extent's points
  Eigen::AlignedBox2d region;
  for (const int32_t f : extent.empty() ? std::span<const int32_t>(slab_faces) : extent) {
    for (int j = 0; j < 3; ++j) {
      region.extend(uwz[size_t(F(f, j))].head<2>());
    }
  }
  for (const Eigen::Vector2d& p : extent_points) {
    region.extend(p);
  }
  if (region.isEmpty()) {
    return r;
  }
  const Eigen::Vector2d size = region.sizes();
  r.lo_ = region.min();
  r.cell_ = std::max(size.maxCoeff() / max_cells, min_cell);
  r.nu_ = std::max(1, int(std::ceil(size.x() / r.cell_)));
  r.nw_ = std::max(1, int(std::ceil(size.y() / r.cell_)));
  const size_t cells = size_t(r.nu_) * size_t(r.nw_);
  // (a face touching a cell within the tolerance of its side counts as reaching in)
  const double slack = 2 * kRasterTolerance;

  // the cells a box in the plane touches, as inclusive index ranges (empty: none)
  auto cell_range = [&](const Eigen::AlignedBox2d& box, int& i0, int& i1, int& j0, int& j1) {
    const Eigen::Vector2d a = (box.min() - r.lo_ - Eigen::Vector2d::Constant(slack)) / r.cell_;
    const Eigen::Vector2d b = (box.max() - r.lo_ + Eigen::Vector2d::Constant(slack)) / r.cell_;
    // (clamped before the conversion: a face far off the grid is no overflow)
    const auto index = [](double x, int n) {
      return int(std::clamp(std::floor(x), -1.0, double(n)));
    };
    i0 = std::max(0, index(a.x(), r.nu_));
    j0 = std::max(0, index(a.y(), r.nw_));
    i1 = std::min(r.nu_ - 1, index(b.x(), r.nu_));
    j1 = std::min(r.nw_ - 1, index(b.y(), r.nw_));
    return i0 <= i1 && j0 <= j1;
  };
  // each cell that face f overlaps seen along n, by `visit(cell)` (false: none)
  const auto for_cells = [&](int32_t f, auto visit) {
    const Eigen::Vector2d p0 = uwz[size_t(F(f, 0))].head<2>(), p1 = uwz[size_t(F(f, 1))].head<2>(),
                          p2 = uwz[size_t(F(f, 2))].head<2>();
    Eigen::AlignedBox2d box(p0);
    box.extend(p1);
    box.extend(p2);
    int i0, i1, j0, j1;
    if (!cell_range(box, i0, i1, j0, j1)) {
      return false;
    }
    for (int i = i0; i <= i1; ++i) {
      for (int j = j0; j <= j1; ++j) {
        const Eigen::Vector2d lo = r.lo_ + r.cell_ * Eigen::Vector2d(i, j);
        if (overlaps(p0, p1, p2, lo, lo + Eigen::Vector2d::Constant(r.cell_), slack)) {
          visit(size_t(i) * size_t(r.nw_) + size_t(j));
        }
      }
    }
    return true;
  };

  // the slab's faces over the grid, seen along n, and how many reach each cell
  std::vector<int32_t> count(cells, 0);
  for (const int32_t f : slab_faces) {
    if (!for_cells(f, [&](size_t cell) { ++count[cell]; })) {
      continue;
    }
    const Eigen::Vector3d& a = uwz[size_t(F(f, 0))];
    const Eigen::Vector3d& b = uwz[size_t(F(f, 1))];
    const Eigen::Vector3d& c = uwz[size_t(F(f, 2))];
    Eigen::AlignedBox2d box(a.head<2>());
    box.extend(b.head<2>());
    box.extend(c.head<2>());
    SupportRaster::Face face;
    face.id = f;
    face.z_max = std::max({a.z(), b.z(), c.z()});
    const Eigen::Vector2d p0 = a.head<2>(), e1 = b.head<2>() - p0, e2 = c.head<2>() - p0;
    const double d = cross_2d(e1, e2);
    face.edge_on = std::abs(d) <= 1e-12 * box.diagonal().squaredNorm();
    if (face.edge_on) {
      face.m[0] = a.head<2>();
      face.m[1] = b.head<2>();
      face.m[2] = c.head<2>();
      face.c.setZero();
      face.g.setZero();
      face.z0 = 0;
    } else {
      // (the height's gradient from the corners' heights; each edge's inward unit normal,
      // whichever way the face winds)
      const double dz1 = b.z() - a.z(), dz2 = c.z() - a.z();
      face.g = Eigen::Vector2d(dz1 * e2.y() - dz2 * e1.y(), dz2 * e1.x() - dz1 * e2.x()) / d;
      face.z0 = a.z() - face.g.dot(p0);
      const double sign = d > 0 ? 1.0 : -1.0;
      const Eigen::Vector2d corner[3] = {p0, p0 + e1, p0 + e2};
      for (int k = 0; k < 3; ++k) {
        const Eigen::Vector2d e = corner[(k + 1) % 3] - corner[k];
        face.m[k] = sign * Eigen::Vector2d(-e.y(), e.x()) / e.norm();
        face.c[k] = -face.m[k].dot(corner[k]);
      }
    }
    r.faces_.push_back(face);
  }

  // the cells' lists (a crowded cell lists none, and decides nothing)
  r.clean_.assign(cells, 0);
  r.offsets_.assign(cells + 1, 0);
  for (size_t cell = 0; cell < cells; ++cell) {
    const bool listed = count[cell] <= max_faces;
    r.clean_[cell] = listed ? 1 : 0;
    r.offsets_[cell + 1] = r.offsets_[cell] + (listed ? count[cell] : 0);
  }
  r.cell_faces_.resize(size_t(r.offsets_[cells]));
  std::vector<int32_t> fill(r.offsets_.begin(), r.offsets_.end() - 1);
  for (size_t k = 0; k < r.faces_.size(); ++k) {
    for_cells(r.faces_[k].id, [&](size_t cell) {
      if (r.clean_[cell]) {
        r.cell_faces_[size_t(fill[cell]++)] = int32_t(k);
      }
    });
  }
  // highest first (ties by index: the same raster from the same mesh)
  for (size_t cell = 0; cell < cells; ++cell) {
    std::sort(r.cell_faces_.begin() + r.offsets_[cell],
              r.cell_faces_.begin() + r.offsets_[cell + 1], [&](int32_t a, int32_t b) {
                const double za = r.faces_[size_t(a)].z_max, zb = r.faces_[size_t(b)].z_max;
                return za > zb || (za == zb && a < b);
              });
  }
  // the cells one face covers alone, well inside its edges and the slab everywhere in them:
  // at the cell's centre by the half-diagonal more (the edge distances change by at most that
  // within the cell, the height by the gradient's length times it), and a nanometre for the
  // rounding of a point's cell. There, the lookup is that face's height (kSole)
  const double reach_in = 0.5 * std::sqrt(2.0) * r.cell_;
  const double inside = kRasterTolerance + reach_in + 1e-9;
  std::vector<double> slope(r.faces_.size());
  for (size_t k = 0; k < r.faces_.size(); ++k) {
    slope[k] = r.faces_[k].g.norm() * reach_in;
  }
  for (int i = 0; i < r.nu_; ++i) {
    for (int j = 0; j < r.nw_; ++j) {
      const size_t cell = size_t(i) * size_t(r.nw_) + size_t(j);
      if (!r.clean_[cell] || r.offsets_[cell + 1] - r.offsets_[cell] != 1) {
        continue;
      }
      const size_t k = size_t(r.cell_faces_[size_t(r.offsets_[cell])]);
      const SupportRaster::Face& f = r.faces_[k];
      const Eigen::Vector2d q = r.lo_ + r.cell_ * Eigen::Vector2d(i + 0.5, j + 0.5);
      if (!f.edge_on &&
          std::min({f.m[0].dot(q) + f.c.x(), f.m[1].dot(q) + f.c.y(), f.m[2].dot(q) + f.c.z()}) >=
              inside &&
          std::abs(f.g.dot(q) + f.z0) + slope[k] <= half_width - kRasterTolerance - 1e-9) {
        r.clean_[cell] = SupportRaster::kSole;
      }
    }
  }
  return r;
}

}  // namespace plinth

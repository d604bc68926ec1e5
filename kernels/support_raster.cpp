// SPDX-License-Identifier: GPL-3.0-or-later
#include "kernels/support_raster.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "kernels/cross_2d.h"

namespace plinth {
namespace {

// faces beyond the slab by less than this may still meet a ray cast in single precision
constexpr double kSlabMargin = 1e-5;  // metres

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
  // the cell, and its faces (none: rays decide there)
  const Eigen::Vector2d g = (uw - lo_) / cell_;
  if (!(g.x() >= 0 && g.y() >= 0 && g.x() < nu_ && g.y() < nw_)) {
    return std::nullopt;
  }
  const size_t cell = size_t(int(g.x())) * size_t(nw_) + size_t(int(g.y()));
  // the one face holding uw strictly inside; on an edge, or in none, the rays decide
  constexpr double kEdge = 1e-9;
  const Face* holder = nullptr;
  Eigen::Vector3d weights;
  for (int32_t k = offsets_[cell]; k < offsets_[cell + 1]; ++k) {
    const Face& f = faces_[size_t(cell_faces_[size_t(k)])];
    const Eigen::Vector2d v = uw - f.p0;
    const double w1 = cross_2d(v, f.e2) * f.inv_d;
    const double w2 = cross_2d(f.e1, v) * f.inv_d;
    const double w0 = 1.0 - w1 - w2;
    const double lowest = std::min({w0, w1, w2});
    if (lowest >= -kEdge) {
      if (lowest <= kEdge || holder) {
        return std::nullopt;
      }
      holder = &f;
      weights = {w0, w1, w2};
    }
  }
  if (!holder) {
    return std::nullopt;
  }
  const double z = weights.dot(holder->z);
  if (std::abs(z) > half_width_) {
    return std::nullopt;
  }
  return RasterHit{holder->id, z};
}

int64_t SupportRaster::clean_cells() const {
  int64_t n = 0;
  for (size_t c = 0; c + 1 < offsets_.size(); ++c) {
    n += offsets_[c + 1] > offsets_[c] ? 1 : 0;
  }
  return n;
}

SupportRaster build_support_raster(const MatX3d& V, const MatX3i& F, const PlaneFrame& plane,
                                   std::span<const int32_t> patch, double half_width, int max_cells,
                                   int max_faces, double min_cell) {
  SupportRaster r;
  r.half_width_ = half_width;
  if (patch.empty()) {
    r.offsets_.assign(1, 0);
    return r;
  }
  // every vertex in the plane's coordinates (u, w) and its height z along n
  const Eigen::Index nv = V.rows();
  std::vector<Eigen::Vector3d> uwz(static_cast<size_t>(nv));
  for (Eigen::Index v = 0; v < nv; ++v) {
    const Eigen::Vector3d d = V.row(v).transpose() - plane.origin;
    uwz[size_t(v)] = {d.dot(plane.u), d.dot(plane.w), d.dot(plane.n)};
  }

  // the patch faces seen along n, and the grid over their extent
  std::vector<char> in_patch(static_cast<size_t>(F.rows()), 0);
  Eigen::AlignedBox2d extent;
  double patch_low = std::numeric_limits<double>::infinity();
  for (const int32_t f : patch) {
    in_patch[size_t(f)] = 1;
    SupportRaster::Face face;
    face.id = f;
    face.p0 = uwz[size_t(F(f, 0))].head<2>();
    face.p1 = uwz[size_t(F(f, 1))].head<2>();
    face.p2 = uwz[size_t(F(f, 2))].head<2>();
    face.z = {uwz[size_t(F(f, 0))].z(), uwz[size_t(F(f, 1))].z(), uwz[size_t(F(f, 2))].z()};
    face.e1 = face.p1 - face.p0;
    face.e2 = face.p2 - face.p0;
    face.inv_d = 1.0 / cross_2d(face.e1, face.e2);  // (infinite seen edge-on: never listed)
    r.faces_.push_back(face);
    patch_low = std::min(patch_low, face.z.minCoeff());
    extent.extend(face.p0);
    extent.extend(face.p1);
    extent.extend(face.p2);
  }
  const Eigen::Vector2d size = extent.sizes();
  r.lo_ = extent.min();
  r.cell_ = std::max(size.maxCoeff() / max_cells, min_cell);
  r.nu_ = std::max(1, int(std::ceil(size.x() / r.cell_)));
  r.nw_ = std::max(1, int(std::ceil(size.y() / r.cell_)));
  const size_t cells = size_t(r.nu_) * size_t(r.nw_);
  // (a face touching a cell within a hair of its side counts as reaching in)
  const double slack = 1e-9 * std::max(size.maxCoeff(), 1e-3);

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

  // cells reached by other faces within the slab (or by a patch face seen edge-on) are
  // unclean; the others count their patch faces. (Faces wholly below the patch's lowest point
  // are met, if at all, after the patch face above them: they leave a cell clean)
  std::vector<int32_t> count(cells, 0);
  std::vector<char> unclean(cells, 0);
  const double reach = half_width + kSlabMargin;
  // whether a face with heights in [z_lo, z_hi] can meet a ray of the window before the patch
  const auto reaches_slab = [&](double z_lo, double z_hi, bool patch_face) {
    return z_hi >= -reach && z_lo <= reach && (patch_face || z_hi >= patch_low - kSlabMargin);
  };
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d& a = uwz[size_t(F(f, 0))];
    const Eigen::Vector3d& b = uwz[size_t(F(f, 1))];
    const Eigen::Vector3d& c = uwz[size_t(F(f, 2))];
    if (!reaches_slab(std::min({a.z(), b.z(), c.z()}), std::max({a.z(), b.z(), c.z()}),
                      in_patch[size_t(f)])) {
      continue;
    }
    Eigen::AlignedBox2d box(a.head<2>());
    box.extend(b.head<2>());
    box.extend(c.head<2>());
    int i0, i1, j0, j1;
    if (!cell_range(box, i0, i1, j0, j1)) {
      continue;
    }
    const double area2 = std::abs(cross_2d(b.head<2>() - a.head<2>(), c.head<2>() - a.head<2>()));
    const bool edge_on = area2 <= 1e-12 * box.diagonal().squaredNorm();
    const bool dirty = !in_patch[size_t(f)] || edge_on;
    for (int i = i0; i <= i1; ++i) {
      for (int j = j0; j <= j1; ++j) {
        const Eigen::Vector2d lo = r.lo_ + r.cell_ * Eigen::Vector2d(i, j);
        if (!overlaps(a.head<2>(), b.head<2>(), c.head<2>(), lo,
                      lo + Eigen::Vector2d::Constant(r.cell_), slack)) {
          continue;
        }
        const size_t cell = size_t(i) * size_t(r.nw_) + size_t(j);
        if (dirty) {
          unclean[cell] = 1;
        } else {
          ++count[cell];
        }
      }
    }
  }

  // the clean cells' lists of patch faces
  r.offsets_.assign(cells + 1, 0);
  for (size_t cell = 0; cell < cells; ++cell) {
    const bool listed = !unclean[cell] && count[cell] <= max_faces;
    r.offsets_[cell + 1] = r.offsets_[cell] + (listed ? count[cell] : 0);
  }
  r.cell_faces_.resize(size_t(r.offsets_[cells]));
  std::vector<int32_t> fill(r.offsets_.begin(), r.offsets_.end() - 1);
  for (size_t k = 0; k < r.faces_.size(); ++k) {
    const SupportRaster::Face& face = r.faces_[k];
    if (!reaches_slab(face.z.minCoeff(), face.z.maxCoeff(), true)) {
      continue;
    }
    Eigen::AlignedBox2d box(face.p0);
    box.extend(face.p1);
    box.extend(face.p2);
    int i0, i1, j0, j1;
    if (!cell_range(box, i0, i1, j0, j1)) {
      continue;
    }
    for (int i = i0; i <= i1; ++i) {
      for (int j = j0; j <= j1; ++j) {
        const Eigen::Vector2d lo = r.lo_ + r.cell_ * Eigen::Vector2d(i, j);
        if (!overlaps(face.p0, face.p1, face.p2, lo, lo + Eigen::Vector2d::Constant(r.cell_),
                      slack)) {
          continue;
        }
        const size_t cell = size_t(i) * size_t(r.nw_) + size_t(j);
        if (fill[cell] < r.offsets_[cell + 1]) {
          r.cell_faces_[size_t(fill[cell]++)] = int32_t(k);
        }
      }
    }
  }
  return r;
}

}  // namespace plinth

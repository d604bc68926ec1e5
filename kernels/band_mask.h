// SPDX-License-Identifier: GPL-3.0-or-later
// Where a triangle mesh's surface lies within a band of heights over a plane, seen along the
// plane's normal: a grid of marked cells. A placement search casts its rays at the marked
// places first, where a part of the object that holds it off its support shows.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "kernels/cluster_samples.h"
#include "kernels/mesh_types.h"

namespace plinth {

/// A grid of cells over a box of a plane's coordinates, some marked (see band_mask).
class BandMask {
 public:
  BandMask() = default;

  /// Whether the cell holding uw (the plane's coordinates) is marked; false outside the box.
  bool marked(const Eigen::Vector2d& uw) const { return marked_at(grid_point(uw)); }

  /// The grid coordinates of uw (the plane's coordinates): cells along u and w from the grid's
  /// corner, an affine map of uw.
  Eigen::Vector2d grid_point(const Eigen::Vector2d& uw) const {
    return {(uw.x() - lo_.x()) * inv_cell_, (uw.y() - lo_.y()) * inv_cell_};
  }

  /// Whether the cell holding grid coordinates g (grid_point) is marked; false off the grid.
  bool marked_at(const Eigen::Vector2d& g) const {
    // (the comparisons also turn away NaN)
    if (!(g.x() >= 0 && g.y() >= 0 && g.x() < double(nu_) && g.y() < double(nw_))) {
      return false;
    }
    return marks_[size_t(int(g.x())) * size_t(nw_) + size_t(int(g.y()))] != 0;
  }

  /// How many cells are marked.
  int64_t marked_cells() const { return marked_cells_; }

 private:
  friend BandMask band_mask(const MatX3d&, const MatX3i&, const PlaneFrame&, double, double, int);
  Eigen::Vector2d lo_ = Eigen::Vector2d::Zero();  // the grid's corner
  double inv_cell_ = 1;                           // 1 / its cells' side
  int nu_ = 0, nw_ = 0;
  std::vector<uint8_t> marks_;  // nu * nw, by rows of u
  int64_t marked_cells_ = 0;
};

/// The cells of a square grid (at most max_cells a side) over the part of `plane` under the
/// #V by 3 positions V and #F by 3 triangles F where they lie between heights lo and hi over
/// it (along n), marking for each triangle reaching that band the cells under the bounding box
/// (in the plane's coordinates, along u and w about its origin) of its part there: its vertices
/// in the band and its edges' crossings of the band's two levels. Every point of the surface
/// in the band projects into a marked cell. Nothing is marked when no triangle reaches the
/// band. O(#V + #F) plus the cells marked.
BandMask band_mask(const MatX3d& V, const MatX3i& F, const PlaneFrame& plane, double lo, double hi,
                   int max_cells = 64);

}  // namespace plinth

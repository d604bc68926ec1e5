// SPDX-License-Identifier: GPL-3.0-or-later
// Where a ray straight down onto a support plane needs no ray: a grid over a planar patch of a
// mesh (a cluster) listing, in each cell that nothing else reaches within a slab about the
// plane, the patch's faces there. A point in such a cell that exactly one of them holds is hit
// on that face, at that face's height: the first hit of the ray from half_width above the plane
// to half_width below, found without the ray.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "kernels/cluster_samples.h"
#include "kernels/mesh_types.h"

namespace plinth {

/// What a ray down a raster's plane meets, decided without the ray.
struct RasterHit {
  int32_t face = -1;  ///< the face met
  double z = 0;       ///< its height above the plane (along n) there
};

/// A grid over a patch's faces seen along a plane's normal (see build_support_raster).
class SupportRaster {
 public:
  SupportRaster() = default;

  /// The first face that a ray from half_width above the plane at uw (the plane's coordinates)
  /// down to half_width below meets, when the raster decides it: uw lies in a cell that only
  /// the patch's faces reach within the slab, strictly inside exactly one of them (1e-9 of its
  /// size from its edges), at a height within the slab. Empty otherwise: cast the ray.
  std::optional<RasterHit> down_hit(const Eigen::Vector2d& uw) const;

  /// How many cells decide (list patch faces).
  int64_t clean_cells() const;

 private:
  friend SupportRaster build_support_raster(const MatX3d&, const MatX3i&, const PlaneFrame&,
                                            std::span<const int32_t>, double, int, int, double);
  // a patch face seen along the normal: its corners in the plane and their heights, and for
  // the point queries its edges from p0 and the inverse of their cross product
  struct Face {
    int32_t id;
    Eigen::Vector2d p0, p1, p2;
    Eigen::Vector3d z;
    Eigen::Vector2d e1, e2;
    double inv_d;
  };
  Eigen::Vector2d lo_ = Eigen::Vector2d::Zero();  // the grid's corner
  double cell_ = 1;                               // its cells' side
  double half_width_ = 0;
  int nu_ = 0, nw_ = 0;
  std::vector<int32_t> offsets_;  // nu * nw + 1, into cell_faces_; an unclean cell lists none
  std::vector<int32_t> cell_faces_;
  std::vector<Face> faces_;
};

/// The raster of the patch `patch` (face rows of F) on `plane`: cells of a square grid over the
/// patch faces' extent in the plane (at most max_cells a side, at least min_cell metres: a
/// finer grid costs more to build than a few queries save), each listing the patch faces that
/// overlap it seen along the normal, unless a face of the mesh outside the patch
/// reaches the slab within half_width of the plane there, above the patch's lowest point (a face
/// wholly below it is met, if at all, after the patch face above it), or more than max_faces
/// patch faces do (then it lists none, and rays decide there). Patch faces seen edge-on leave
/// their cells to the rays as well. O(#F) plus the cells the faces cover, to build.
SupportRaster build_support_raster(const MatX3d& V, const MatX3i& F, const PlaneFrame& plane,
                                   std::span<const int32_t> patch, double half_width,
                                   int max_cells = 1024, int max_faces = 16,
                                   double min_cell = 0.005);

}  // namespace plinth

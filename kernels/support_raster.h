// SPDX-License-Identifier: GPL-3.0-or-later
// Where a ray straight down a plane's normal needs no ray: a grid over a region of the plane
// listing, in each cell, every face of a mesh that reaches the slab about the plane there. A
// point well inside a cell's faces (or well clear of all of them) is answered exactly: the
// first face the ray from half_width above the plane to half_width below meets, at its height,
// or nothing. Only points within a hair of a face's edge, of the slab's two sides or of another
// face at the same height, and cells crowded with faces, are left to the rays.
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
  int32_t face = -1;  ///< the face met first; -1: the ray meets nothing within the slab
  double z = 0;       ///< its height above the plane (along n) there
};

/// A grid over faces seen along a plane's normal (see build_support_raster).
class SupportRaster {
 public:
  SupportRaster() = default;

  /// The first face that a ray from half_width above the plane at uw (the plane's coordinates)
  /// down to half_width below meets (face -1: none), when the raster decides it: uw lies in a
  /// cell of the grid holding at most max_faces faces that reach the slab, more than
  /// kRasterTolerance from every edge of those faces (seen along the normal), from the slab's
  /// sides and from the heights of the others it lies in. Empty otherwise: cast the ray.
  std::optional<RasterHit> down_hit(const Eigen::Vector2d& uw) const;

  /// How many cells decide (hold no more faces than the limit).
  int64_t clean_cells() const;

 private:
  friend SupportRaster build_support_raster(const MatX3d&, const MatX3i&, const PlaneFrame&,
                                            std::span<const int32_t>, double, int, int, double,
                                            std::span<const Eigen::Vector2d>);
  // a face seen along the normal: its height as a linear function of the plane's coordinates
  // (z = g.uw + z0), the highest of its corners, and its edges' lines (the signed distance to
  // edge k is m_k.uw + c_k, positive inside); seen edge-on (no inside), its three corners in m
  // instead
  struct Face {
    int32_t id;
    bool edge_on;
    double z_max, z0;
    Eigen::Vector2d g;
    Eigen::Vector2d m[3];
    Eigen::Vector3d c;
  };
  Eigen::Vector2d lo_ = Eigen::Vector2d::Zero();  // the grid's corner
  double cell_ = 1;                               // its cells' side
  double half_width_ = 0;
  int nu_ = 0, nw_ = 0;
  std::vector<int32_t> offsets_;  // nu * nw + 1, into cell_faces_ (each cell's highest first)
  std::vector<uint8_t> clean_;    // nu * nw: the cell decides (kSole: one face covers it)
  static constexpr uint8_t kSole = 2;
  std::vector<int32_t> cell_faces_;
  std::vector<Face> faces_;
};

/// How near (metres) a point may come to a face's edge, a slab side or another face's height
/// before a raster leaves it to the rays, which are cast in single precision.
inline constexpr double kRasterTolerance = 1e-5;

/// The raster of `plane` over the region the faces `extent` (rows of F) cover seen along its
/// normal (empty: every face reaching the slab), as a square grid of at most max_cells a side
/// and cells of at least min_cell metres (a finer grid costs more to build than a few queries
/// save). Each cell lists every face of the mesh that overlaps it seen along the normal and
/// reaches the slab within half_width of the plane (unless more than max_faces do: then it
/// decides nothing). O(#F) plus the cells the faces cover, to build. The region also covers
/// `extent_points` (the plane's coordinates): where else queries will come.
SupportRaster build_support_raster(const MatX3d& V, const MatX3i& F, const PlaneFrame& plane,
                                   std::span<const int32_t> extent, double half_width,
                                   int max_cells = 1024, int max_faces = 16,
                                   double min_cell = 0.005,
                                   std::span<const Eigen::Vector2d> extent_points = {});

}  // namespace plinth

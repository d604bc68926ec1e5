// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "kernels/mesh_types.h"

namespace plinth {

/// Thresholds for cutting an organized point cloud's grid into triangles.
struct GridTriangulationOptions {
  /// A triangle is dropped when any edge is longer than this, metres.
  double max_edge = 0.05;
  /// A triangle is dropped when its vertices' ranges from the sensor differ by more than this
  /// fraction of the nearest one (a depth jump); sensor noise grows with range, so relative.
  double max_depth_jump = 0.05;
};

/// Triangles of an organized point cloud and the points they use.
struct GridTriangulation {
  MatX3d V;                     ///< #U by 3: the valid points used by some triangle
  MatX3i F;                     ///< #F by 3 indices into V, wound to face the sensor
  std::vector<int64_t> source;  ///< #U: grid index (row * width + column) of each vertex
  int64_t invalid_points = 0;   ///< points that are NaN or infinite
  int64_t dropped_cells = 0;    ///< triangles refused by the edge or depth-jump threshold
};

/// Triangulate an organized point cloud as a grid, cutting at missing points and depth jumps.
///
/// Each grid cell of four points gives two triangles split along its shorter diagonal, or one
/// when a corner is missing. A triangle is kept when all its points are finite, no edge exceeds
/// `max_edge`, and (max range - min range) <= max_depth_jump * min range, where range is the
/// distance to `p_sensor`.
///
/// P: (width * height) by 3 points in row-major grid order, NaN where the sensor saw nothing;
/// p_sensor: the sensor origin in the points' frame.
GridTriangulation grid_triangulation(const MatX3d& P, int64_t width, int64_t height,
                                     const Eigen::Vector3d& p_sensor,
                                     const GridTriangulationOptions& options);

/// Whether a triangle passes the grid triangulation's thresholds (for checks on its output).
bool grid_triangle_ok(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                      const Eigen::Vector3d& p_sensor, const GridTriangulationOptions& options);

}  // namespace plinth

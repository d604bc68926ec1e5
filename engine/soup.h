// SPDX-License-Identifier: GPL-3.0-or-later
// What a reader hands to the model builder: the file's content before any repair.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "kernels/mesh_types.h"

namespace plinth {

/// One mesh of a file, in the file's own frame (node transforms already applied), unrepaired.
struct SoupPart {
  std::string name;
  MatX3d V;  ///< #V by 3 positions as read
  /// Polygons: face f has indices poly_indices[poly_offsets[f] .. poly_offsets[f+1]), into V.
  std::vector<int64_t> poly_offsets{0};
  std::vector<int32_t> poly_indices;
  /// Index in the file of face f (file order over all parts); faces are numbered as read.
  std::vector<int64_t> file_face;

  /// Number of polygons.
  size_t num_faces() const { return poly_offsets.size() - 1; }
};

/// The whole file's content: meshes, or a point cloud.
struct Soup {
  std::vector<SoupPart> parts;
  /// Point cloud: parts[0].V holds the points, no faces. Organized clouds give width x height
  /// (row-major, NaN for missing points); unorganized ones have height 1.
  bool is_cloud = false;
  int64_t cloud_width = 0;
  int64_t cloud_height = 0;
  Eigen::Vector3d p_sensor = Eigen::Vector3d::Zero();  ///< where the sensor stood
  std::string format;  ///< short name of the file format, e.g. "off", "pcd binary_compressed"
};

}  // namespace plinth

// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "kernels/mesh_types.h"

namespace plinth {

/// A repaired triangle mesh and where its faces came from.
struct Mesh {
  MatX3d V;  ///< #V by 3 positions, metres
  MatX3i F;  ///< #F by 3 indices, consistently wound where the surface allows, outward if closed
  std::vector<int64_t> face_source;  ///< #F: index of the file face (polygon) each triangle is of
  std::vector<int32_t> face_part;    ///< #F: index into part_names
  std::vector<std::string> part_names;
  int64_t file_faces = 0;  ///< faces (polygons, or grid cells' triangles) the source had
};

}  // namespace plinth

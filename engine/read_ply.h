// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <string>
#include <string_view>

#include "engine/soup.h"

namespace plinth {

/// Read a PLY file (ascii, binary_little_endian, binary_big_endian) strictly: the vertex element
/// must have x, y, z; the face element's vertex_indices (or vertex_index) list gives polygons;
/// other elements and properties are read past. A PLY without faces is a point cloud, organized
/// when its header carries PCL's `obj_info num_cols W` and `obj_info num_rows H`.
/// Errors name the element, the record and, for ascii, the line.
///
/// bytes: the file's content; path: its name, for messages.
Soup read_ply(std::string_view bytes, const std::string& path);

}  // namespace plinth

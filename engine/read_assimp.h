// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <string>

#include "engine/soup.h"

namespace plinth {

/// Read a mesh file through assimp (OBJ, STL, glTF/GLB, Collada and the other formats assimp
/// knows). Each mesh instance in the node tree becomes one part with its node's accumulated
/// transform applied; lines and points are left out (a file of points only is an unorganized
/// cloud). Coordinates stay in the file's axes (no up-axis turn); Collada units become metres.
/// assimp's own data checks run, and indices and coordinates are checked again here.
///
/// path: the file to read.
Soup read_assimp(const std::string& path);

}  // namespace plinth

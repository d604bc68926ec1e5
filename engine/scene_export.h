// SPDX-License-Identifier: GPL-3.0-or-later
// A placement result as one file a mesh viewer opens: the environment and the object at each
// pose.
#pragma once

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "engine/mesh.h"

namespace plinth {

/// Throw the InputError export_scene would for a path whose extension it cannot write (to
/// check before the work that produces the scene).
void check_export_format(const std::string& path);

/// Write the environment (frame W) and copies of the object at poses X_WO to `path`, by its
/// extension: `.glb` (binary glTF 2.0: one node per copy sharing one object mesh, turned from
/// plinth's z-up to glTF's y-up) or `.ply` (binary, all merged, coloured per vertex). Written
/// through a temporary and a rename; an InputError naming the file for an unknown extension or
/// an unwritable path.
void export_scene(const std::string& path, const Mesh& env, const Mesh& object,
                  const std::vector<Eigen::Isometry3d>& X_WO);

}  // namespace plinth

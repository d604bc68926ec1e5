// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <Eigen/Core>
#include <vector>

#include "kernels/mesh_types.h"

namespace plinth::gen {

/// An axis-aligned box [lo, hi], metres.
struct Box {
  Eigen::Vector3d lo;
  Eigen::Vector3d hi;
};

/// The boundary of a union of axis-aligned boxes as one watertight triangle mesh.
///
/// The box coordinates cut space into a rectilinear grid; each grid cell inside some box is
/// solid, and every cell face between a solid and an empty cell becomes two triangles wound
/// outward. Grid nodes are shared, so the surface has no cracks or T-junctions; it is manifold
/// as long as no two boxes meet along an edge only.
void box_union(const std::vector<Box>& boxes, MatX3d& V, MatX3i& F);

}  // namespace plinth::gen

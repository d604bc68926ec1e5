// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstdint>
#include <vector>

#include "kernels/mesh_types.h"

namespace plinth {

/// Split points into `parts` spatially compact groups of (nearly) equal size: recursive median
/// splits along the longest side of each group's bounding box (a k-d tree's top levels).
/// Deterministic for the same input; the two halves of each split are made in parallel.
/// parts: a power of two >= 1.
///
/// P: #P by 3 points. Returns #P part ids in [0, parts).
std::vector<int32_t> spatial_partition(const MatX3d& P, int parts);

}  // namespace plinth

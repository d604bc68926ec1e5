// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstdint>
#include <vector>

#include "kernels/mesh_types.h"

namespace plinth {

/// Split points into `parts` spatially compact groups of (nearly) equal size: the top levels of
/// a k-d tree, each split at the median along the longest side of its group's bounding box. The
/// splits are chosen on a sample (every stride-th point, about 2,048 a part; all points when
/// there are fewer), then every point goes down the tree, in parallel: the groups are equal
/// to within the sample's error (a few percent), exactly equal when all points are
/// sampled. Deterministic for the same input. parts: a power of two >= 1.
///
/// P: #P by 3 points. Returns #P part ids in [0, parts).
std::vector<int32_t> spatial_partition(const MatX3d& P, int parts);

}  // namespace plinth

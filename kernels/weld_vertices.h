// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <vector>

#include "kernels/mesh_types.h"

namespace plinth {

/// Result of weld_vertices.
struct WeldResult {
  MatX3d V;  ///< #W by 3 welded positions (each the first vertex of its group)
  std::vector<int32_t> old_to_new;  ///< #V: index into V of each input vertex
};

/// Merge vertices closer than `tolerance` (metres, >= 0) to an earlier vertex.
///
/// Vertices are visited in input order; each joins the first kept vertex within `tolerance`
/// (Chebyshev distance, checked in the 27 neighbouring cells of a hash grid with cells of size
/// `tolerance`), else it is kept. The result depends only on the input order, never on hashing.
/// `tolerance == 0` merges exact duplicates only.
///
/// V: #V by 3 positions, all finite.
WeldResult weld_vertices(const MatX3d& V, double tolerance);

}  // namespace plinth

// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstdint>
#include <vector>

#include "kernels/face_adjacency.h"

namespace plinth {

/// Connected components of the dual graph.
struct FaceComponents {
  std::vector<int32_t> component;  ///< #F: component id, numbered by each one's lowest face
  int32_t count = 0;
};

/// Connected components of the dual graph (faces joined across shared edges), by union-find
/// over its edges. manifold_only: join across edges of exactly two faces only, so pieces that
/// meet at a non-manifold edge (fins, T-joints) count as separate.
FaceComponents face_components(const FaceAdjacency& adjacency, int64_t num_faces,
                               bool manifold_only = false);

}  // namespace plinth

// SPDX-License-Identifier: GPL-3.0-or-later
// Convex pieces of a mesh for the physics referee: each connected component that is convex
// stays whole; the others are split by HACD (Mamou's hierarchical approximate convex
// decomposition, Debian's libbullet-extras-dev). Only this file sees HACD.
#pragma once

#include <cstdint>
#include <vector>

#include "kernels/face_components.h"
#include "kernels/mesh_types.h"

namespace plinth {

/// How finely a concave component is split.
struct ConvexDecompositionOptions {
  /// The deepest a piece's hull may stand off the surface it stands for, metres (HACD's
  /// concavity, given in the mesh's units rather than HACD's normalized ones).
  double concavity = 0.002;
  /// A component whose every face lies within this of its hull's surface is convex, metres.
  double convex_tolerance = 1e-4;
  /// A concave component with more faces than this is simplified by vertex clustering to at
  /// most this many before HACD (whose time grows steeply with the face count); its pieces are
  /// still the hulls of its own vertices.
  int64_t max_faces = 2000;
};

/// A partition of a mesh's faces into pieces, each to be simulated as the hull of its faces'
/// vertices.
struct ConvexDecomposition {
  std::vector<int32_t> face_piece;  ///< #F: piece of each face, in [0, num_pieces)
  int32_t num_pieces = 0;
};

/// Convex decomposition of V (#V by 3), F (#F by 3) with its connected components
/// (face_components). Pieces are numbered component by component in component order, so the
/// result is the same on any number of threads (components run in parallel on the TBB pool).
/// A component with fewer than four points off one plane is one (flat) piece.
ConvexDecomposition convex_decomposition(const MatX3d& V, const MatX3i& F,
                                         const FaceComponents& components,
                                         const ConvexDecompositionOptions& options = {});

/// The point set of each piece: the vertices of its faces, #P by 3 each, in piece order.
std::vector<MatX3d> piece_points(const MatX3d& V, const MatX3i& F,
                                 const ConvexDecomposition& decomposition);

}  // namespace plinth

// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstdint>
#include <vector>

#include "kernels/face_adjacency.h"
#include "kernels/mesh_types.h"

namespace plinth {

/// What orient_faces did and found.
struct OrientResult {
  std::vector<int32_t> component;  ///< #F: component id, faces joined across manifold edges
  int32_t num_components = 0;
  int64_t flipped = 0;    ///< faces whose winding was reversed
  int64_t conflicts = 0;  ///< manifold edges left with both faces winding the same way
  std::vector<uint8_t> component_closed;  ///< per component: every edge manifold, no conflict
};

/// Make the winding of neighbouring faces agree, and point closed components outward.
///
/// Faces are joined across manifold edges (two faces) only; a non-manifold edge gives no
/// orientation constraint. Within each component, a breadth-first walk from its lowest face
/// fixes each neighbour so the shared edge runs opposite ways in the two faces; the walk's
/// result or its mirror is kept, whichever reverses fewer faces. A component that cannot be
/// oriented (a Möbius strip) keeps `conflicts`. A closed component whose signed volume is
/// negative is then reversed whole, so its normals point out, unless it lies inside another
/// closed component: then it bounds a cavity and keeps its inward winding.
///
/// V: #V by 3 positions; F: #F by 3 indices, rewritten in place; adj: face_adjacency(F).
/// Reversing a face swaps its last two indices, which leaves its edge ids as a set unchanged.
OrientResult orient_faces(const MatX3d& V, MatX3i& F, const FaceAdjacency& adj);

}  // namespace plinth

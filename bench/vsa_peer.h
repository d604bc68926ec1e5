// SPDX-License-Identifier: GPL-3.0-or-later
// CGAL's Variational Shape Approximation as the peer of plinth's clustering, behind a small
// interface so only vsa_peer.cpp pays CGAL's compile cost.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "kernels/mesh_types.h"

namespace plinth::bench {

/// Partition a mesh into `proxies` planar proxies with CGAL's approximate_triangle_mesh (L21
/// metric, hierarchical seeding, default iterations). Returns #F proxy ids, or nullopt when the
/// mesh is not a valid CGAL Surface_mesh (non-manifold).
std::optional<std::vector<int32_t>> vsa_face_proxies(const MatX3d& V, const MatX3i& F,
                                                     size_t proxies);

}  // namespace plinth::bench

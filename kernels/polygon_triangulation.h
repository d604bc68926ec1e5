// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "kernels/mesh_types.h"

namespace plinth {

/// Split one planar (or nearly planar) polygon into triangles by ear clipping.
///
/// The polygon is projected onto the plane of its Newell normal; ears are clipped in order, so
/// convex and concave simple polygons both come out right and keep the polygon's winding.
/// A polygon with no clean ear left (self-intersecting, or collinear) is finished as a fan.
///
/// V: #V by 3 positions; loop: the polygon's vertex indices in order (at least 3).
/// Appends loop.size() - 2 triangles to `out`.
void triangulate_polygon(const MatX3d& V, std::span<const int32_t> loop,
                         std::vector<std::array<int32_t, 3>>& out);

}  // namespace plinth

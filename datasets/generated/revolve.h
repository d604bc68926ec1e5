// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <Eigen/Core>
#include <vector>

#include "kernels/mesh_types.h"

namespace plinth::gen {

/// Turn a profile about the z axis into a closed surface of n segments.
///
/// profile: (r, z) points from one pole to the other, first and last on the axis (r = 0),
/// all others with r > 0. Segment k spans angles [(2k-1)π/n, (2k+1)π/n], so segment 0 is
/// centred on +x. Vertices of profile point i (r > 0) are numbered ring_start[i] + k.
/// Winding is left to the caller (orient_faces makes a closed result consistent and outward).
void revolve(const std::vector<Eigen::Vector2d>& profile, int n, MatX3d& V, MatX3i& F,
             std::vector<int32_t>& ring_start);

/// Cross-section area of the n-gon inscribed in a circle of radius r.
double ngon_area(double r, int n);

}  // namespace plinth::gen

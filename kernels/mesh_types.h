// SPDX-License-Identifier: GPL-3.0-or-later
// Plain array types shared by the kernels: row-major so a mesh is two contiguous buffers.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>

namespace plinth {

/// #V by 3 vertex positions, one row per vertex, metres.
using MatX3d = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
/// #F by 3 triangle vertex indices, one row per triangle, counter-clockwise seen from outside.
using MatX3i = Eigen::Matrix<int32_t, Eigen::Dynamic, 3, Eigen::RowMajor>;

}  // namespace plinth

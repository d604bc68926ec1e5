// SPDX-License-Identifier: GPL-3.0-or-later
// Tiny meshes the kernel tests share.
#pragma once

#include "kernels/mesh_types.h"

namespace plinth::test {

/// Unit cube [0,1]^3, 8 vertices, 12 triangles wound outward.
inline void unit_cube(MatX3d& V, MatX3i& F) {
  V.resize(8, 3);
  V << 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0, 0, 1, 1, 0, 1, 1, 1, 1, 0, 1, 1;
  F.resize(12, 3);
  F << 0, 2, 1, 0, 3, 2,  // bottom (z = 0), facing -z
      4, 5, 6, 4, 6, 7,   // top, +z
      0, 1, 5, 0, 5, 4,   // y = 0, -y
      2, 3, 7, 2, 7, 6,   // y = 1, +y
      1, 2, 6, 1, 6, 5,   // x = 1, +x
      3, 0, 4, 3, 4, 7;   // x = 0, -x
}

/// The triangles of an n by n grid of quads over (n + 1)^2 vertices numbered row by row (vertex
/// r (n + 1) + c at row r, column c), two a quad, each split along the same diagonal.
inline MatX3i grid_faces(int n) {
  MatX3i F(2 * n * n, 3);
  for (int r = 0, f = 0; r < n; ++r) {
    for (int c = 0; c < n; ++c) {
      const int a = r * (n + 1) + c;
      F.row(f++) << a, a + 1, a + n + 2;
      F.row(f++) << a, a + n + 2, a + n + 1;
    }
  }
  return F;
}

}  // namespace plinth::test

// SPDX-License-Identifier: GPL-3.0-or-later
#include "datasets/generated/box_union.h"

#include <algorithm>
#include <array>
#include <map>

namespace plinth::gen {

void box_union(const std::vector<Box>& boxes, MatX3d& V, MatX3i& F) {
  // the grid lines of each axis: every box face coordinate
  std::array<std::vector<double>, 3> cuts;
  for (const Box& b : boxes) {
    for (int a = 0; a < 3; ++a) {
      cuts[size_t(a)].push_back(b.lo[a]);
      cuts[size_t(a)].push_back(b.hi[a]);
    }
  }
  for (auto& c : cuts) {
    std::sort(c.begin(), c.end());
    c.erase(std::unique(c.begin(), c.end()), c.end());
  }
  const int nx = int(cuts[0].size()) - 1;
  const int ny = int(cuts[1].size()) - 1;
  const int nz = int(cuts[2].size()) - 1;

  // mark the solid cells: those whose centre lies in a box
  auto solid = [&](int i, int j, int k) {
    if (i < 0 || j < 0 || k < 0 || i >= nx || j >= ny || k >= nz) {
      return false;
    }
    const Eigen::Vector3d c(0.5 * (cuts[0][size_t(i)] + cuts[0][size_t(i + 1)]),
                            0.5 * (cuts[1][size_t(j)] + cuts[1][size_t(j + 1)]),
                            0.5 * (cuts[2][size_t(k)] + cuts[2][size_t(k + 1)]));
    for (const Box& b : boxes) {
      if ((c.array() > b.lo.array()).all() && (c.array() < b.hi.array()).all()) {
        return true;
      }
    }
    return false;
  };

  // grid nodes on demand, numbered in order of first use
  std::map<std::array<int, 3>, int32_t> node;
  std::vector<Eigen::Vector3d> points;
  auto vertex = [&](int i, int j, int k) {
    auto [it, inserted] = node.emplace(std::array<int, 3>{i, j, k}, int32_t(points.size()));
    if (inserted) {
      points.emplace_back(cuts[0][size_t(i)], cuts[1][size_t(j)], cuts[2][size_t(k)]);
    }
    return it->second;
  };

  // a quad between a solid cell and an empty neighbour along axis a, facing the neighbour
  std::vector<std::array<int32_t, 3>> tris;
  for (int i = 0; i < nx; ++i) {
    for (int j = 0; j < ny; ++j) {
      for (int k = 0; k < nz; ++k) {
        if (!solid(i, j, k)) {
          continue;
        }
        const std::array<int, 3> cell = {i, j, k};
        for (int a = 0; a < 3; ++a) {
          for (int side = 0; side < 2; ++side) {
            std::array<int, 3> n = cell;
            n[size_t(a)] += side ? 1 : -1;
            if (solid(n[0], n[1], n[2])) {
              continue;
            }
            // the face's corners: the two other axes (u, w) span it, counter-clockwise about
            // the outward axis direction
            const int u = (a + 1) % 3;
            const int w = (a + 2) % 3;
            std::array<int32_t, 4> q;
            const int corner[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
            for (int c = 0; c < 4; ++c) {
              std::array<int, 3> g = cell;
              g[size_t(a)] += side;
              g[size_t(u)] += corner[c][0];
              g[size_t(w)] += corner[c][1];
              q[size_t(c)] = vertex(g[0], g[1], g[2]);
            }
            if (side) {
              tris.push_back({q[0], q[1], q[2]});
              tris.push_back({q[0], q[2], q[3]});
            } else {
              tris.push_back({q[0], q[2], q[1]});
              tris.push_back({q[0], q[3], q[2]});
            }
          }
        }
      }
    }
  }

  // copy out
  V.resize(Eigen::Index(points.size()), 3);
  for (size_t p = 0; p < points.size(); ++p) {
    V.row(Eigen::Index(p)) = points[p].transpose();
  }
  F.resize(Eigen::Index(tris.size()), 3);
  for (size_t t = 0; t < tris.size(); ++t) {
    F.row(Eigen::Index(t)) << tris[t][0], tris[t][1], tris[t][2];
  }
}

}  // namespace plinth::gen

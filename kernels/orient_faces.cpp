// SPDX-License-Identifier: GPL-3.0-or-later
#include "kernels/orient_faces.h"

#include <Eigen/Geometry>
#include <utility>

namespace plinth {
namespace {

// +1 when face f runs from a to b, -1 when from b to a, 0 when the edge is not in f
int edge_direction(const MatX3i& F, int32_t f, int32_t a, int32_t b) {
  for (int k = 0; k < 3; ++k) {
    if (F(f, k) == a && F(f, (k + 1) % 3) == b) {
      return 1;
    }
    if (F(f, k) == b && F(f, (k + 1) % 3) == a) {
      return -1;
    }
  }
  return 0;
}

void reverse_face(MatX3i& F, int32_t f) { std::swap(F(f, 1), F(f, 2)); }

}  // namespace

OrientResult orient_faces(const MatX3d& V, MatX3i& F, const FaceAdjacency& adj) {
  const int32_t nf = static_cast<int32_t>(F.rows());
  OrientResult out;
  out.component.assign(size_t(nf), -1);
  std::vector<uint8_t> flip(size_t(nf), 0);  // reversal chosen by the walk, relative to input
  std::vector<int32_t> queue;
  std::vector<int32_t> members;

  for (int32_t seed = 0; seed < nf; ++seed) {
    if (out.component[size_t(seed)] >= 0) {
      continue;
    }
    // breadth-first walk over manifold edges from the lowest unvisited face
    const int32_t c = out.num_components++;
    bool closed = true;
    int64_t conflicts = 0;
    members.clear();
    queue.assign(1, seed);
    out.component[size_t(seed)] = c;
    for (size_t head = 0; head < queue.size(); ++head) {
      const int32_t f = queue[head];
      members.push_back(f);
      for (int k = 0; k < 3; ++k) {
        const int32_t e = adj.face_edges[size_t(3 * f + k)];
        if (e < 0) {
          continue;
        }
        if (adj.edge_valence(size_t(e)) != 2) {
          closed = false;
          continue;
        }
        const int64_t q = adj.edge_face_offsets[size_t(e)];
        const int32_t g = adj.edge_faces[size_t(q)] == f ? adj.edge_faces[size_t(q + 1)]
                                                         : adj.edge_faces[size_t(q)];
        const auto [a, b] = adj.edge_vertices[size_t(e)];
        // directions as they will be after the chosen flips: they must be opposite
        const int df = edge_direction(F, f, a, b) * (flip[size_t(f)] ? -1 : 1);
        const int dg_input = edge_direction(F, g, a, b);
        if (out.component[size_t(g)] < 0) {
          flip[size_t(g)] = (dg_input == df) ? 1 : 0;
          out.component[size_t(g)] = c;
          queue.push_back(g);
        } else if (g > f && dg_input * (flip[size_t(g)] ? -1 : 1) == df) {
          ++conflicts;  // counted once per edge, from its lower face
        }
      }
    }

    // keep the walk's orientation or its mirror, whichever reverses fewer faces
    int64_t reversed = 0;
    for (int32_t f : members) {
      reversed += flip[size_t(f)];
    }
    const bool mirror = 2 * reversed > static_cast<int64_t>(members.size());
    for (int32_t f : members) {
      flip[size_t(f)] ^= mirror ? 1 : 0;
    }

    // a closed, orientable component must enclose positive volume
    closed = closed && conflicts == 0;
    if (closed) {
      double six_volume = 0.0;
      const Eigen::RowVector3d o = V.row(F(members[0], 0));
      for (int32_t f : members) {
        const Eigen::RowVector3d a = V.row(F(f, 0)) - o;
        const Eigen::RowVector3d b = V.row(F(f, 1)) - o;
        const Eigen::RowVector3d d = V.row(F(f, 2)) - o;
        const double s = a.dot(b.cross(d));
        six_volume += flip[size_t(f)] ? -s : s;
      }
      if (six_volume < 0.0) {
        for (int32_t f : members) {
          flip[size_t(f)] ^= 1;
        }
      }
    }
    out.component_closed.push_back(closed ? 1 : 0);
    out.conflicts += conflicts;
  }

  // apply the reversals
  for (int32_t f = 0; f < nf; ++f) {
    if (flip[size_t(f)]) {
      reverse_face(F, f);
      ++out.flipped;
    }
  }
  return out;
}

}  // namespace plinth

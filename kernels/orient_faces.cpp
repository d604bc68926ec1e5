// SPDX-License-Identifier: GPL-3.0-or-later
#include "kernels/orient_faces.h"

#include <Eigen/Geometry>
#include <cmath>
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

// whether the ray p + t d (t > 0) crosses triangle (a, b, c) (Möller and Trumbore)
bool ray_crosses(const Eigen::Vector3d& p, const Eigen::Vector3d& d, const Eigen::Vector3d& a,
                 const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d e1 = b - a, e2 = c - a;
  const Eigen::Vector3d q = d.cross(e2);
  const double det = e1.dot(q);
  if (std::abs(det) < 1e-300) {
    return false;
  }
  const Eigen::Vector3d s = p - a;
  const double u = s.dot(q) / det;
  if (u < 0 || u > 1) {
    return false;
  }
  const Eigen::Vector3d r = s.cross(e1);
  const double v = d.dot(r) / det;
  if (v < 0 || u + v > 1) {
    return false;
  }
  return e2.dot(r) / det > 0;
}

}  // namespace

OrientResult orient_faces(const MatX3d& V, MatX3i& F, const FaceAdjacency& adj) {
  const int32_t nf = static_cast<int32_t>(F.rows());
  OrientResult out;
  out.component.assign(size_t(nf), -1);
  std::vector<uint8_t> flip(size_t(nf), 0);  // reversal chosen by the walk, relative to input
  std::vector<int32_t> queue;
  std::vector<int32_t> members;
  std::vector<int32_t> inverted;  // closed components enclosing negative volume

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
        inverted.push_back(c);
      }
    }
    out.component_closed.push_back(closed ? 1 : 0);
    out.conflicts += conflicts;
  }

  // an inverted closed component is turned outward unless it lies inside another closed one:
  // then it is a cavity, wound inward on purpose (odd crossings of the other's faces along a
  // skew ray from one of its vertices, after a bounding-box check)
  if (!inverted.empty()) {
    std::vector<Eigen::AlignedBox3d> boxes(size_t(out.num_components));
    std::vector<std::vector<int32_t>> faces_of(size_t(out.num_components));
    for (int32_t f = 0; f < nf; ++f) {
      const int32_t c = out.component[size_t(f)];
      faces_of[size_t(c)].push_back(f);
      for (int k = 0; k < 3; ++k) {
        boxes[size_t(c)].extend(V.row(F(f, k)).transpose());
      }
    }
    const Eigen::Vector3d dir(0.5773, 0.5774, 0.5775);
    for (const int32_t c : inverted) {
      const Eigen::Vector3d p = V.row(F(faces_of[size_t(c)][0], 0)).transpose();
      bool nested = false;
      for (int32_t d = 0; d < out.num_components && !nested; ++d) {
        if (d == c || !out.component_closed[size_t(d)] ||
            !boxes[size_t(d)].contains(boxes[size_t(c)])) {
          continue;
        }
        int crossings = 0;
        for (const int32_t f : faces_of[size_t(d)]) {
          crossings += ray_crosses(p, dir, V.row(F(f, 0)).transpose(), V.row(F(f, 1)).transpose(),
                                   V.row(F(f, 2)).transpose())
                           ? 1
                           : 0;
        }
        nested = crossings % 2 == 1;
      }
      if (!nested) {
        for (const int32_t f : faces_of[size_t(c)]) {
          flip[size_t(f)] ^= 1;
        }
      }
    }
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

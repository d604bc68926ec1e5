// SPDX-License-Identifier: GPL-3.0-or-later
#include "kernels/face_adjacency.h"

#include <algorithm>
#include <memory>
#include <stdexcept>
#include <utility>

extern "C" {
#include <cs.h>
}

namespace plinth {
namespace {

struct CsFree {
  void operator()(cs_dl* A) const { cs_dl_spfree(A); }
};
using CsPtr = std::unique_ptr<cs_dl, CsFree>;

}  // namespace

FaceAdjacency face_adjacency(const MatX3i& F, int64_t num_vertices) {
  const int64_t nf = F.rows();
  FaceAdjacency adj;
  adj.face_edges.assign(static_cast<size_t>(3 * nf), -1);

  // Fᵀ in compressed columns: column f holds the three vertices of face f
  CsPtr Ft(cs_dl_spalloc(num_vertices, nf, 3 * nf, 0, 0));
  if (!Ft) {
    throw std::bad_alloc();
  }
  for (int64_t f = 0; f <= nf; ++f) {
    Ft->p[f] = 3 * f;
  }
  for (int64_t f = 0; f < nf; ++f) {
    for (int k = 0; k < 3; ++k) {
      Ft->i[3 * f + k] = F(f, k);
    }
  }

  // vertex -> faces: the incidence matrix itself, columns = vertices, rows ascending
  CsPtr VF(cs_dl_transpose(Ft.get(), 0));
  if (!VF) {
    throw std::bad_alloc();
  }

  // room for every side of every face as an edge (at most 3 #F edges and 3 #F edge faces)
  adj.edge_vertices.reserve(size_t(3 * nf / 2 + 64));
  adj.edge_faces.reserve(size_t(3 * nf));
  adj.edge_face_offsets.reserve(size_t(3 * nf / 2 + 65));
  adj.edge_face_offsets.push_back(0);

  // each vertex a pairs with neighbours b > a: (b, face, side of the face) entries packed as
  // b << 32 | f << 2 | k, grouped into edges; a vertex has few, so they are sorted by insertion.
  // k is the side (F(f, k), F(f, k + 1)) of f, or 3 where f repeats a vertex. A face's two
  // other vertices are both written and kept where above a, without a branch: with scanned
  // vertex ids the tests go either way at random. (A face id has 30 bits of the key.)
  if (nf >= (int64_t(1) << 30)) {
    throw std::invalid_argument("face_adjacency: more than 2^30 faces");
  }
  std::vector<uint64_t> sides;
  const int64_t nnz = VF->p[num_vertices];
  for (int64_t a = 0; a < num_vertices; ++a) {
    const int64_t q0 = VF->p[a], q1 = VF->p[a + 1];
    // (room for two sides a face entry, grown only: a shrink and regrow would refill it)
    if (sides.size() < size_t(2 * (q1 - q0) + 1)) {
      sides.resize(size_t(2 * (q1 - q0) + 1));
    }
    size_t n = 0;
    for (int64_t q = q0; q < q1; ++q) {
      const int32_t f = static_cast<int32_t>(VF->i[q]);
      // the faces a few entries on, fetched ahead: the walk meets them out of order
      if (q + 16 < nnz) {
        __builtin_prefetch(&F(VF->i[q + 16], 0));
      }
      // a face listing a twice appears twice in the column: take it once
      if (q > q0 && VF->i[q - 1] == f) {
        continue;
      }
      const int32_t v[3] = {F(f, 0), F(f, 1), F(f, 2)};
      const bool degenerate = v[0] == v[1] || v[1] == v[2] || v[0] == v[2];
      // the first place of a; b1 follows a (side i), b2 precedes it (side i + 2)
      const int i = int(v[0] != a) * (1 + int(v[1] != a));
      const int i1 = i == 2 ? 0 : i + 1, i2 = i == 0 ? 2 : i - 1;
      const int32_t b1 = v[i1], b2 = v[i2];
      const uint64_t face = uint64_t(uint32_t(f)) << 2;
      sides[n] = (uint64_t(uint32_t(b1)) << 32) | face | uint64_t(degenerate ? 3 : i);
      n += size_t(b1 > a);
      sides[n] = (uint64_t(uint32_t(b2)) << 32) | face | uint64_t(degenerate ? 3 : i2);
      n += size_t(b2 > a && b2 != b1);
    }
    for (size_t s = 1; s < n; ++s) {
      const uint64_t x = sides[s];
      size_t t = s;
      for (; t > 0 && x < sides[t - 1]; --t) {
        sides[t] = sides[t - 1];
      }
      sides[t] = x;
    }
    for (size_t s = 0; s < n;) {
      const int32_t b = int32_t(sides[s] >> 32);
      const int32_t e = static_cast<int32_t>(adj.edge_vertices.size());
      adj.edge_vertices.push_back({static_cast<int32_t>(a), b});
      for (; s < n && int32_t(sides[s] >> 32) == b; ++s) {
        if (s > 0 && sides[s - 1] == sides[s]) {
          continue;  // a face repeating a vertex lists the edge twice
        }
        const int32_t f = int32_t(uint32_t(sides[s]) >> 2);
        const int k = int(sides[s] & 3);
        adj.edge_faces.push_back(f);
        if (k < 3) {
          adj.face_edges[size_t(3 * f + k)] = e;
          continue;
        }
        // a face that repeats a vertex: every side on (a, b) is this edge
        for (int j = 0; j < 3; ++j) {
          const int32_t u = F(f, j);
          const int32_t w = F(f, (j + 1) % 3);
          if ((u == a && w == b) || (u == b && w == a)) {
            adj.face_edges[size_t(3 * f + j)] = e;
          }
        }
      }
      adj.edge_face_offsets.push_back(static_cast<int64_t>(adj.edge_faces.size()));
    }
  }

  // dual graph: count each face's neighbours over all its edges, then fill
  adj.neighbor_offsets.assign(static_cast<size_t>(nf + 1), 0);
  for (size_t e = 0; e < adj.num_edges(); ++e) {
    const int64_t valence = adj.edge_valence(e);
    for (int64_t q = adj.edge_face_offsets[e]; q < adj.edge_face_offsets[e + 1]; ++q) {
      adj.neighbor_offsets[size_t(adj.edge_faces[size_t(q)] + 1)] += valence - 1;
    }
  }
  for (int64_t f = 0; f < nf; ++f) {
    adj.neighbor_offsets[size_t(f + 1)] += adj.neighbor_offsets[size_t(f)];
  }
  std::vector<int64_t> fill(adj.neighbor_offsets.begin(), adj.neighbor_offsets.end() - 1);
  adj.neighbors.resize(static_cast<size_t>(adj.neighbor_offsets.back()));
  adj.neighbor_edges.resize(adj.neighbors.size());
  for (size_t e = 0; e < adj.num_edges(); ++e) {
    const int64_t lo = adj.edge_face_offsets[e];
    const int64_t hi = adj.edge_face_offsets[e + 1];
    for (int64_t q = lo; q < hi; ++q) {
      for (int64_t r = lo; r < hi; ++r) {
        if (q != r) {
          const int32_t f = adj.edge_faces[size_t(q)];
          adj.neighbors[size_t(fill[size_t(f)])] = adj.edge_faces[size_t(r)];
          adj.neighbor_edges[size_t(fill[size_t(f)]++)] = static_cast<int32_t>(e);
        }
      }
    }
  }

  // sort each face's neighbours (with their edges, by insertion: a face has few) so the graph
  // does not depend on edge order
  for (int64_t f = 0; f < nf; ++f) {
    const size_t lo = size_t(adj.neighbor_offsets[size_t(f)]);
    const size_t hi = size_t(adj.neighbor_offsets[size_t(f + 1)]);
    for (size_t q = lo + 1; q < hi; ++q) {
      const int32_t g = adj.neighbors[q], e = adj.neighbor_edges[q];
      size_t t = q;
      for (; t > lo && (g < adj.neighbors[t - 1] ||
                        (g == adj.neighbors[t - 1] && e < adj.neighbor_edges[t - 1]));
           --t) {
        adj.neighbors[t] = adj.neighbors[t - 1];
        adj.neighbor_edges[t] = adj.neighbor_edges[t - 1];
      }
      adj.neighbors[t] = g;
      adj.neighbor_edges[t] = e;
    }
  }
  return adj;
}

}  // namespace plinth

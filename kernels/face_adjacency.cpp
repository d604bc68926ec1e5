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

  // each vertex a pairs with neighbours b > a; group the (b, face) pairs into edges
  std::vector<std::pair<int32_t, int32_t>> pairs;
  adj.edge_face_offsets.push_back(0);
  for (int64_t a = 0; a < num_vertices; ++a) {
    pairs.clear();
    for (int64_t q = VF->p[a]; q < VF->p[a + 1]; ++q) {
      const int32_t f = static_cast<int32_t>(VF->i[q]);
      // a face listing a twice appears twice in the column: take it once
      if (q > VF->p[a] && VF->i[q - 1] == f) {
        continue;
      }
      int32_t last = -1;
      for (int k = 0; k < 3; ++k) {
        const int32_t b = F(f, k);
        if (b > a && b != last) {
          pairs.emplace_back(b, f);
          last = b;
        }
      }
    }
    std::sort(pairs.begin(), pairs.end());
    pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
    for (size_t s = 0; s < pairs.size();) {
      const int32_t b = pairs[s].first;
      const int32_t e = static_cast<int32_t>(adj.edge_vertices.size());
      adj.edge_vertices.push_back({static_cast<int32_t>(a), b});
      for (; s < pairs.size() && pairs[s].first == b; ++s) {
        const int32_t f = pairs[s].second;
        adj.edge_faces.push_back(f);
        // record which side of f this edge is
        for (int k = 0; k < 3; ++k) {
          const int32_t u = F(f, k);
          const int32_t v = F(f, (k + 1) % 3);
          if ((u == a && v == b) || (u == b && v == a)) {
            adj.face_edges[size_t(3 * f + k)] = e;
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

  // sort each face's neighbours (with their edges) so the graph does not depend on edge order
  std::vector<std::pair<int32_t, int32_t>> row;
  for (int64_t f = 0; f < nf; ++f) {
    const int64_t lo = adj.neighbor_offsets[size_t(f)];
    const int64_t hi = adj.neighbor_offsets[size_t(f + 1)];
    row.clear();
    for (int64_t q = lo; q < hi; ++q) {
      row.emplace_back(adj.neighbors[size_t(q)], adj.neighbor_edges[size_t(q)]);
    }
    std::sort(row.begin(), row.end());
    for (int64_t q = lo; q < hi; ++q) {
      adj.neighbors[size_t(q)] = row[size_t(q - lo)].first;
      adj.neighbor_edges[size_t(q)] = row[size_t(q - lo)].second;
    }
  }
  return adj;
}

}  // namespace plinth

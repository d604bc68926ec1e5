// SPDX-License-Identifier: GPL-3.0-or-later
#include "kernels/face_adjacency.h"

#include <algorithm>
#include <memory>
#include <stdexcept>
#include <utility>

#include "kernels/parallel_for.h"

extern "C" {
#include <cs.h>
}

namespace plinth {
namespace {

struct CsFree {
  void operator()(cs_di* A) const { cs_di_spfree(A); }
};
using CsPtr = std::unique_ptr<cs_di, CsFree>;

// the edges of a range of vertices, numbered from 0 within the range
struct EdgeRun {
  std::vector<std::array<int32_t, 2>> edge_vertices;
  std::vector<int32_t> edge_faces;
  std::vector<int64_t> edge_face_offsets;  // one past each edge's faces, from the run's start
  // the face sides given an edge, (3 f + k, edge), where the run's edges are not yet the global
  // ones (the sides are then set once the runs are laid end to end)
  std::vector<std::array<int32_t, 2>> sides;
};

// The edges (a, b), b > a, of the vertices a in [v0, v1), in (a, b) order, into run, and the
// edge of each face side met: into face_edges where the run is the only one (its numbers are
// then the global ones), else into run.sides. Each vertex a pairs with its neighbours b > a:
// (b, face, side of the face) entries packed as b << 32 | f << 2 | k, grouped into edges; a
// vertex has few, so they are sorted by insertion. k is the side (F(f, k), F(f, k + 1)) of f,
// or 3 where f repeats a vertex. A face's two other vertices are both written and kept where
// above a, without a branch: with scanned vertex ids the tests go either way at random. (A face
// id has 30 bits of the key.)
void walk_vertices(const cs_di& VF, const MatX3i& F, int64_t v0, int64_t v1, bool only_run,
                   EdgeRun& run, std::vector<int32_t>& face_edges) {
  const int64_t nnz = VF.p[VF.n];
  // room for the run's edges: each face entry gives at most two sides, each side one edge face
  const size_t entries = size_t(VF.p[v1] - VF.p[v0]);
  run.edge_vertices.reserve(entries / 2 + 64);
  run.edge_faces.reserve(entries + 64);
  run.edge_face_offsets.reserve(entries / 2 + 64);
  if (!only_run) {
    run.sides.reserve(entries + 64);
  }
  // side k of face f is edge e
  const auto set_side = [&](int32_t f, int k, int32_t e) {
    if (only_run) {
      face_edges[size_t(3 * f + k)] = e;
    } else {
      run.sides.push_back({3 * f + k, e});
    }
  };
  std::vector<uint64_t> sides;
  for (int64_t a = v0; a < v1; ++a) {
    const int64_t q0 = VF.p[a], q1 = VF.p[a + 1];
    // (room for two sides a face entry, grown only: a shrink and regrow would refill it)
    if (sides.size() < size_t(2 * (q1 - q0) + 1)) {
      sides.resize(size_t(2 * (q1 - q0) + 1));
    }
    // the sides (a, b), b > a, of a's faces
    size_t n = 0;
    for (int64_t q = q0; q < q1; ++q) {
      const int32_t f = static_cast<int32_t>(VF.i[q]);
      // the faces a few entries on, fetched ahead: the walk meets them out of order
      if (q + 16 < nnz) {
        __builtin_prefetch(&F(VF.i[q + 16], 0));
      }
      // a face listing a twice appears twice in the column: take it once
      if (q > q0 && VF.i[q - 1] == f) {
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
    // in (b, face, side) order
    for (size_t s = 1; s < n; ++s) {
      const uint64_t x = sides[s];
      size_t t = s;
      for (; t > 0 && x < sides[t - 1]; --t) {
        sides[t] = sides[t - 1];
      }
      sides[t] = x;
    }
    // one edge for each b, listing its faces
    for (size_t s = 0; s < n;) {
      const int32_t b = int32_t(sides[s] >> 32);
      const int32_t e = static_cast<int32_t>(run.edge_vertices.size());
      run.edge_vertices.push_back({static_cast<int32_t>(a), b});
      for (; s < n && int32_t(sides[s] >> 32) == b; ++s) {
        if (s > 0 && sides[s - 1] == sides[s]) {
          continue;  // a face repeating a vertex lists the edge twice
        }
        const int32_t f = int32_t(uint32_t(sides[s]) >> 2);
        const int k = int(sides[s] & 3);
        run.edge_faces.push_back(f);
        if (k < 3) {
          set_side(f, k, e);
          continue;
        }
        // a face that repeats a vertex: every side on (a, b) is this edge
        for (int j = 0; j < 3; ++j) {
          const int32_t u = F(f, j);
          const int32_t w = F(f, (j + 1) % 3);
          if ((u == a && w == b) || (u == b && w == a)) {
            set_side(f, j, e);
          }
        }
      }
      run.edge_face_offsets.push_back(static_cast<int64_t>(run.edge_faces.size()));
    }
  }
}

// the distinct edges of face f (its sides' edges, -1 and repeats left out), into out; their
// number
int distinct_edges(const std::vector<int32_t>& face_edges, int64_t f, std::array<int32_t, 3>& out) {
  int n = 0;
  for (int k = 0; k < 3; ++k) {
    const int32_t e = face_edges[size_t(3 * f + k)];
    if (e >= 0 && (n == 0 || out[0] != e) && (n < 2 || out[1] != e)) {
      out[size_t(n++)] = e;
    }
  }
  return n;
}

}  // namespace

FaceAdjacency face_adjacency(const MatX3i& F, int64_t num_vertices) {
  const int64_t nf = F.rows();
  // (so that a face side's place 3 f + k, and every edge number, fit 31 bits)
  if (nf >= (int64_t(1) << 29)) {
    throw std::invalid_argument("face_adjacency: 2^29 faces or more");
  }
  // (CXSparse's int version: vertex ids are its row numbers)
  if (num_vertices >= (int64_t(1) << 31)) {
    throw std::invalid_argument("face_adjacency: 2^31 vertices or more");
  }
  FaceAdjacency adj;
  adj.face_edges.assign(static_cast<size_t>(3 * nf), -1);

  // Fᵀ in compressed columns: column f holds the three vertices of face f, so the index buffer
  // (row-major, 32-bit) is its row indices as it is, and only the column starts are made
  std::vector<int> column_starts(static_cast<size_t>(nf + 1));
  for (int64_t f = 0; f <= nf; ++f) {
    column_starts[size_t(f)] = int(3 * f);
  }
  cs_di Ft;
  Ft.nzmax = int(3 * nf);
  Ft.m = int(num_vertices);
  Ft.n = int(nf);
  Ft.p = column_starts.data();
  Ft.i = const_cast<int*>(F.data());  // (read only: the transpose does not write its input)
  Ft.x = nullptr;
  Ft.nz = -1;

  // vertex -> faces: the incidence matrix itself, columns = vertices, rows ascending
  CsPtr VF(cs_di_transpose(&Ft, 0));
  if (!VF) {
    throw std::bad_alloc();
  }
  column_starts = {};

  // The edges, walked in vertex runs (at once where the pool has threads; one run on one
  // thread), each run numbering its own edges; the runs' edges are then laid end to end, and
  // the face sides set to their global numbers (by one thread: the sides of a face lie in
  // different runs, and threads setting them at once would share the cache lines). The edges
  // come out the same for any number of runs, in (first vertex, second vertex) order
  const int64_t nnz = VF->p[num_vertices];
  const int64_t kEntriesPerRun = 8192;
  const int64_t num_runs =
      parallel_threads() > 1 ? std::clamp<int64_t>(nnz / kEntriesPerRun, 1, 64) : 1;
  // run r: the vertices from first[r], splitting the face entries about evenly
  std::vector<int64_t> first(size_t(num_runs) + 1, num_vertices);
  for (int64_t r = 0; r < num_runs; ++r) {
    first[size_t(r)] = std::lower_bound(VF->p, VF->p + num_vertices, nnz * r / num_runs) - VF->p;
  }
  std::vector<EdgeRun> runs(static_cast<size_t>(num_runs));
  parallel_for(int64_t(0), num_runs, [&](int64_t r) {
    walk_vertices(*VF, F, first[size_t(r)], first[size_t(r) + 1], num_runs == 1, runs[size_t(r)],
                  adj.face_edges);
  });
  VF.reset();

  // the runs end to end: where each run's edges and edge faces start
  std::vector<int64_t> edge_start(size_t(num_runs) + 1, 0), face_start(size_t(num_runs) + 1, 0);
  for (size_t r = 0; r < size_t(num_runs); ++r) {
    edge_start[r + 1] = edge_start[r] + int64_t(runs[r].edge_vertices.size());
    face_start[r + 1] = face_start[r] + int64_t(runs[r].edge_faces.size());
  }
  if (num_runs == 1) {
    // (one run: its arrays are the adjacency's, and its numbers already global)
    adj.edge_vertices = std::move(runs[0].edge_vertices);
    adj.edge_faces = std::move(runs[0].edge_faces);
    adj.edge_face_offsets.reserve(runs[0].edge_face_offsets.size() + 1);
    adj.edge_face_offsets.push_back(0);
    adj.edge_face_offsets.insert(adj.edge_face_offsets.end(), runs[0].edge_face_offsets.begin(),
                                 runs[0].edge_face_offsets.end());
  } else {
    adj.edge_vertices.resize(size_t(edge_start.back()));
    adj.edge_faces.resize(size_t(face_start.back()));
    adj.edge_face_offsets.resize(size_t(edge_start.back()) + 1);
    adj.edge_face_offsets[0] = 0;
    parallel_for(int64_t(0), num_runs, [&](int64_t r) {
      EdgeRun& run = runs[size_t(r)];
      const int64_t e0 = edge_start[size_t(r)], q0 = face_start[size_t(r)];
      std::copy(run.edge_vertices.begin(), run.edge_vertices.end(), adj.edge_vertices.begin() + e0);
      std::copy(run.edge_faces.begin(), run.edge_faces.end(), adj.edge_faces.begin() + q0);
      for (size_t e = 0; e < run.edge_face_offsets.size(); ++e) {
        adj.edge_face_offsets[size_t(e0) + e + 1] = q0 + run.edge_face_offsets[e];
      }
    });
    for (size_t r = 0; r < size_t(num_runs); ++r) {
      for (const auto& [side, e] : runs[r].sides) {
        adj.face_edges[size_t(side)] = e + int32_t(edge_start[r]);
      }
    }
  }
  runs.clear();

  // the dual graph, face by face in parallel: each face's neighbours are the other faces of its
  // distinct edges. First their number, then (after the offsets) the neighbours themselves, in
  // (neighbour, edge) order so the graph does not depend on edge order. A face of three edges of
  // two faces each (most faces) goes without a branch: which side comes first, and which face of
  // an edge is the other, are coin tosses on scanned meshes
  constexpr int64_t kFacesPerRange = 8192;
  const auto valence = [&](int32_t e) { return adj.edge_valence(size_t(e)); };
  const auto interior = [&](int64_t f) {
    const int32_t* e = &adj.face_edges[size_t(3 * f)];
    return e[0] >= 0 && e[1] >= 0 && e[2] >= 0 && valence(e[0]) == 2 && valence(e[1]) == 2 &&
           valence(e[2]) == 2;
  };
  adj.neighbor_offsets.resize(static_cast<size_t>(nf + 1));
  adj.neighbor_offsets[0] = 0;
  parallel_for_ranges(int64_t(0), nf, kFacesPerRange, [&](const IndexRange<int64_t>& range) {
    for (int64_t f = range.begin(); f < range.end(); ++f) {
      // the number of its neighbours
      std::array<int32_t, 3> edges;
      const int n = distinct_edges(adj.face_edges, f, edges);
      int64_t count = 0;
      for (int j = 0; j < n; ++j) {
        count += valence(edges[size_t(j)]) - 1;
      }
      adj.neighbor_offsets[size_t(f + 1)] = count;
    }
  });
  for (int64_t f = 0; f < nf; ++f) {
    adj.neighbor_offsets[size_t(f + 1)] += adj.neighbor_offsets[size_t(f)];
  }
  adj.neighbors.resize(static_cast<size_t>(adj.neighbor_offsets.back()));
  adj.neighbor_edges.resize(adj.neighbors.size());
  parallel_for_ranges(int64_t(0), nf, kFacesPerRange, [&](const IndexRange<int64_t>& range) {
    for (int64_t f = range.begin(); f < range.end(); ++f) {
      const size_t lo = size_t(adj.neighbor_offsets[size_t(f)]);
      if (interior(f)) {
        // the other face across each side (the two faces of an edge xor f), as (face, edge)
        // keys, sorted by a network of selects
        std::array<uint64_t, 3> key;
        for (size_t k = 0; k < 3; ++k) {
          const int32_t e = adj.face_edges[size_t(3 * f) + k];
          const int64_t q = adj.edge_face_offsets[size_t(e)];
          const int32_t g = adj.edge_faces[size_t(q)] ^ adj.edge_faces[size_t(q + 1)] ^ int32_t(f);
          key[k] = (uint64_t(uint32_t(g)) << 32) | uint32_t(e);
        }
        const auto order = [&](size_t i, size_t j) {
          const uint64_t a = std::min(key[i], key[j]), b = std::max(key[i], key[j]);
          key[i] = a;
          key[j] = b;
        };
        order(0, 1);
        order(1, 2);
        order(0, 1);
        for (size_t k = 0; k < 3; ++k) {
          adj.neighbors[lo + k] = int32_t(key[k] >> 32);
          adj.neighbor_edges[lo + k] = int32_t(uint32_t(key[k]));
        }
        continue;
      }
      // any other face: the other faces of each distinct edge, by insertion (a face has few)
      std::array<int32_t, 3> edges;
      const int n = distinct_edges(adj.face_edges, f, edges);
      size_t hi = lo;
      for (int j = 0; j < n; ++j) {
        const int32_t e = edges[size_t(j)];
        for (int64_t q = adj.edge_face_offsets[size_t(e)]; q < adj.edge_face_offsets[size_t(e) + 1];
             ++q) {
          const int32_t g = adj.edge_faces[size_t(q)];
          if (g == f) {
            continue;
          }
          size_t t = hi++;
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
    }
  });
  return adj;
}

}  // namespace plinth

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
// edge of each face side: into face_edges where the run is the only one (its numbers are then
// the global ones), else into run.sides. SV lists the sides 3 f + k that each vertex owns (the
// sides (F(f, k), F(f, k + 1)) whose lower vertex it is), ascending: each as its other vertex b
// and its place, b << 32 | 3 f + k, sorted by insertion (a vertex has few), then grouped into
// edges; the faces of an edge come out ascending, a face that repeats a vertex (two sides on
// one edge) once.
void walk_vertices(const cs_di& SV, const MatX3i& F, int64_t v0, int64_t v1, bool only_run,
                   EdgeRun& run, std::vector<int32_t>& face_edges) {
  const int64_t nnz = SV.p[SV.n];
  // room for the run's edges: each side is of one edge and one edge face at most
  const size_t entries = size_t(SV.p[v1] - SV.p[v0]);
  run.edge_vertices.reserve(entries / 2 + 64);
  run.edge_faces.reserve(entries + 64);
  run.edge_face_offsets.reserve(entries / 2 + 64);
  if (!only_run) {
    run.sides.reserve(entries + 64);
  }
  // side s is edge e
  const auto set_side = [&](int32_t s, int32_t e) {
    if (only_run) {
      face_edges[size_t(s)] = e;
    } else {
      run.sides.push_back({s, e});
    }
  };
  std::vector<uint64_t> sides;
  for (int64_t a = v0; a < v1; ++a) {
    const int64_t q0 = SV.p[a], q1 = SV.p[a + 1];
    // (room for its sides, grown only: a shrink and regrow would refill it)
    if (sides.size() < size_t(q1 - q0)) {
      sides.resize(size_t(q1 - q0));
    }
    // a's sides, each by its other vertex (the higher one of its face side)
    size_t n = 0;
    for (int64_t q = q0; q < q1; ++q) {
      const int32_t s = SV.i[q];
      // the faces a few entries on, fetched ahead: the walk meets them out of order
      if (q + 16 < nnz) {
        __builtin_prefetch(&F(SV.i[q + 16] / 3, 0));
      }
      const int32_t f = s / 3, k = s - 3 * f;
      const int32_t b = std::max(F(f, k), F(f, k == 2 ? 0 : k + 1));
      sides[n++] = (uint64_t(uint32_t(b)) << 32) | uint32_t(s);
    }
    // in (b, side) order
    for (size_t t0 = 1; t0 < n; ++t0) {
      const uint64_t x = sides[t0];
      size_t t = t0;
      for (; t > 0 && x < sides[t - 1]; --t) {
        sides[t] = sides[t - 1];
      }
      sides[t] = x;
    }
    // one edge for each b, listing its faces
    for (size_t t = 0; t < n;) {
      const int32_t b = int32_t(sides[t] >> 32);
      const int32_t e = static_cast<int32_t>(run.edge_vertices.size());
      run.edge_vertices.push_back({static_cast<int32_t>(a), b});
      int32_t last_face = -1;
      for (; t < n && int32_t(sides[t] >> 32) == b; ++t) {
        const int32_t s = int32_t(uint32_t(sides[t]));
        const int32_t f = s / 3;
        if (f != last_face) {
          run.edge_faces.push_back(f);  // (a face repeating a vertex has two sides here)
          last_face = f;
        }
        set_side(s, e);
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
  // (CXSparse's int version: vertex ids are its row numbers, with one row past them)
  if (num_vertices >= (int64_t(1) << 31) - 1) {
    throw std::invalid_argument("face_adjacency: 2^31 - 1 vertices or more");
  }
  FaceAdjacency adj;
  adj.face_edges.assign(static_cast<size_t>(3 * nf), -1);

  // the side-vertex incidence in compressed columns: column 3 f + k, side (F(f, k), F(f, k + 1))
  // of face f, holds its lower vertex (a side on one vertex, of a face that repeats it, holds
  // row num_vertices, which no walk visits)
  const int64_t ns = 3 * nf;
  std::vector<int> column_starts(static_cast<size_t>(ns + 1));
  std::vector<int> owner(static_cast<size_t>(ns));
  parallel_for_ranges(int64_t(0), nf, int64_t(16384), [&](const IndexRange<int64_t>& range) {
    for (int64_t f = range.begin(); f < range.end(); ++f) {
      for (int64_t k = 0; k < 3; ++k) {
        const int32_t u = F(f, k), w = F(f, k == 2 ? 0 : k + 1);
        column_starts[size_t(3 * f + k)] = int(3 * f + k);
        owner[size_t(3 * f + k)] = u != w ? std::min(u, w) : int(num_vertices);
      }
    }
  });
  column_starts[size_t(ns)] = int(ns);
  cs_di SVt;
  SVt.nzmax = int(ns);
  SVt.m = int(num_vertices + 1);
  SVt.n = int(ns);
  SVt.p = column_starts.data();
  SVt.i = owner.data();
  SVt.x = nullptr;
  SVt.nz = -1;

  // vertex -> the sides it owns: its transpose, columns = vertices, rows ascending
  CsPtr SV(cs_di_transpose(&SVt, 0));
  if (!SV) {
    throw std::bad_alloc();
  }
  column_starts = {};
  owner = {};

  // The edges, walked in vertex runs (at once where the pool has threads; one run on one
  // thread), each run numbering its own edges; the runs' edges are then laid end to end, and
  // the face sides set to their global numbers (by one thread: the sides of a face lie in
  // different runs, and threads setting them at once would share the cache lines). The edges
  // come out the same for any number of runs, in (first vertex, second vertex) order
  const int64_t nnz = SV->p[num_vertices];
  const int64_t kEntriesPerRun = 8192;
  const int64_t num_runs =
      parallel_threads() > 1 ? std::clamp<int64_t>(nnz / kEntriesPerRun, 1, 64) : 1;
  // run r: the vertices from first[r], splitting the sides about evenly
  std::vector<int64_t> first(size_t(num_runs) + 1, num_vertices);
  for (int64_t r = 0; r < num_runs; ++r) {
    first[size_t(r)] = std::lower_bound(SV->p, SV->p + num_vertices, nnz * r / num_runs) - SV->p;
  }
  std::vector<EdgeRun> runs(static_cast<size_t>(num_runs));
  parallel_for(int64_t(0), num_runs, [&](int64_t r) {
    walk_vertices(*SV, F, first[size_t(r)], first[size_t(r) + 1], num_runs == 1, runs[size_t(r)],
                  adj.face_edges);
  });
  SV.reset();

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

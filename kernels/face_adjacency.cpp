// SPDX-License-Identifier: GPL-3.0-or-later
#include "kernels/face_adjacency.h"

#include <tbb/global_control.h>
#include <tbb/task_arena.h>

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

  // the edges of a range of vertices: each vertex a pairs with neighbours b > a, numbered in
  // vertex order from 0 within the range
  struct Edges {
    std::vector<std::array<int32_t, 2>> vertices;
    std::vector<int32_t> faces;
    std::vector<int64_t> offsets;  // after each edge, into faces
    // sides to point at their edge once the range's first edge id is known: (3 f + k, edge);
    // the first range writes face_edges at once instead
    std::vector<std::pair<int32_t, int32_t>> sides;
  };
  // (b, face, side of the face) entries of one vertex, grouped into edges; a vertex has few, so
  // they are sorted by insertion
  struct Side {
    int32_t b, f, k;  // k: the side (F(f, k), F(f, k + 1)) of f, or -1: f repeats a vertex
    bool operator<(const Side& o) const { return b != o.b ? b < o.b : f < o.f; }
  };
  const int64_t nnz = VF->p[num_vertices];
  auto walk = [&]<bool first>(int64_t a_begin, int64_t a_end, Edges& out) {
    // room for every side of the range's faces as an edge
    const size_t entries = size_t(VF->p[a_end] - VF->p[a_begin]);
    out.vertices.reserve(entries / 2 + 64);
    out.faces.reserve(entries);
    out.offsets.reserve(entries / 2 + 64);
    if constexpr (!first) {
      out.sides.reserve(entries);
    }
    auto point = [&](int32_t f, int k, int32_t e) {
      if constexpr (first) {
        adj.face_edges[size_t(3 * f + k)] = e;
      } else {
        out.sides.emplace_back(3 * f + k, e);
      }
    };
    std::vector<Side> sides;
    for (int64_t a = a_begin; a < a_end; ++a) {
      sides.clear();
      for (int64_t q = VF->p[a]; q < VF->p[a + 1]; ++q) {
        const int32_t f = static_cast<int32_t>(VF->i[q]);
        // the faces a few entries on, fetched ahead: the walk meets them out of order
        if (q + 16 < nnz) {
          __builtin_prefetch(&F(VF->i[q + 16], 0));
        }
        // a face listing a twice appears twice in the column: take it once
        if (q > VF->p[a] && VF->i[q - 1] == f) {
          continue;
        }
        const int32_t v[3] = {F(f, 0), F(f, 1), F(f, 2)};
        const bool degenerate = v[0] == v[1] || v[1] == v[2] || v[0] == v[2];
        const int i = v[0] == a ? 0 : (v[1] == a ? 1 : 2);
        int32_t last = -1;
        for (int k = 0; k < 3; ++k) {
          const int32_t b = v[k];
          if (b > a && b != last) {
            // b follows a: side i; a follows b: side k
            sides.push_back({b, f, degenerate ? -1 : (k == (i + 1) % 3 ? i : k)});
            last = b;
          }
        }
      }
      for (size_t s = 1; s < sides.size(); ++s) {
        const Side x = sides[s];
        size_t t = s;
        for (; t > 0 && x < sides[t - 1]; --t) {
          sides[t] = sides[t - 1];
        }
        sides[t] = x;
      }
      for (size_t s = 0; s < sides.size();) {
        const int32_t b = sides[s].b;
        const int32_t e = static_cast<int32_t>(out.vertices.size());
        out.vertices.push_back({static_cast<int32_t>(a), b});
        for (; s < sides.size() && sides[s].b == b; ++s) {
          const int32_t f = sides[s].f;
          if (s > 0 && sides[s - 1].b == b && sides[s - 1].f == f) {
            continue;  // a face repeating a vertex lists the edge twice
          }
          out.faces.push_back(f);
          if (sides[s].k >= 0) {
            point(f, sides[s].k, e);
            continue;
          }
          // a face that repeats a vertex: every side on (a, b) is this edge
          for (int k = 0; k < 3; ++k) {
            const int32_t u = F(f, k);
            const int32_t w = F(f, (k + 1) % 3);
            if ((u == a && w == b) || (u == b && w == a)) {
              point(f, k, e);
            }
          }
        }
        out.offsets.push_back(static_cast<int64_t>(out.faces.size()));
      }
    }
  };

  // the vertices in ranges of about equal incidence, one a thread (large meshes only), walked
  // at once; the edges are the same for any number of ranges
  const int64_t threads = std::min<int64_t>(
      tbb::this_task_arena::max_concurrency(),
      int64_t(tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism)));
  const int64_t ranges = nf < 32768 ? 1 : std::clamp<int64_t>(threads, 1, 8);
  std::vector<int64_t> starts(size_t(ranges) + 1, num_vertices);
  starts[0] = 0;
  for (int64_t r = 1, a = 0; r < ranges; ++r) {
    while (a < num_vertices && VF->p[a] < r * nnz / ranges) {
      ++a;
    }
    starts[size_t(r)] = a;
  }
  std::vector<Edges> parts(static_cast<size_t>(ranges));
  parallel_for(int64_t(0), ranges, [&](int64_t r) {
    if (r == 0) {
      walk.operator()<true>(starts[0], starts[1], parts[0]);
    } else {
      walk.operator()<false>(starts[size_t(r)], starts[size_t(r) + 1], parts[size_t(r)]);
    }
  });

  // the ranges' edges one after another: the first's arrays as they are, the others appended
  // with their edge and edge-face ids shifted
  adj.edge_vertices = std::move(parts[0].vertices);
  adj.edge_faces = std::move(parts[0].faces);
  adj.edge_face_offsets.reserve(adj.edge_vertices.size() + 1);
  adj.edge_face_offsets.push_back(0);
  adj.edge_face_offsets.insert(adj.edge_face_offsets.end(), parts[0].offsets.begin(),
                               parts[0].offsets.end());
  for (size_t r = 1; r < parts.size(); ++r) {
    const int32_t edge_base = static_cast<int32_t>(adj.edge_vertices.size());
    const int64_t face_base = static_cast<int64_t>(adj.edge_faces.size());
    adj.edge_vertices.insert(adj.edge_vertices.end(), parts[r].vertices.begin(),
                             parts[r].vertices.end());
    adj.edge_faces.insert(adj.edge_faces.end(), parts[r].faces.begin(), parts[r].faces.end());
    for (const int64_t o : parts[r].offsets) {
      adj.edge_face_offsets.push_back(o + face_base);
    }
    for (const auto& [slot, e] : parts[r].sides) {
      adj.face_edges[size_t(slot)] = e + edge_base;
    }
  }

  if (ranges > 1) {
    // dual graph, in parallel over faces: each face's neighbours are the other faces of its
    // distinct edges, sorted (with their edges, by insertion: a face has few) so the graph does
    // not depend on edge order; the same arrays as the serial pass over the edges below, which
    // is faster on one thread (it reads the edges in order)
    auto face_distinct_edges = [&](int64_t f, std::array<int32_t, 3>& edges) {
      int n = 0;
      for (int k = 0; k < 3; ++k) {
        const int32_t e = adj.face_edges[size_t(3 * f + k)];
        if (e >= 0 && (n == 0 || edges[0] != e) && (n < 2 || edges[1] != e)) {
          edges[size_t(n++)] = e;
        }
      }
      return n;
    };
    adj.neighbor_offsets.assign(static_cast<size_t>(nf + 1), 0);
    parallel_for_ranges(int64_t(0), nf, int64_t(8192), [&](const IndexRange<int64_t>& range) {
      for (int64_t f = range.begin(); f < range.end(); ++f) {
        std::array<int32_t, 3> edges;
        const int n = face_distinct_edges(f, edges);
        int64_t count = 0;
        for (int k = 0; k < n; ++k) {
          count += adj.edge_valence(size_t(edges[size_t(k)])) - 1;
        }
        adj.neighbor_offsets[size_t(f + 1)] = count;
      }
    });
    for (int64_t f = 0; f < nf; ++f) {
      adj.neighbor_offsets[size_t(f + 1)] += adj.neighbor_offsets[size_t(f)];
    }
    adj.neighbors.resize(static_cast<size_t>(adj.neighbor_offsets.back()));
    adj.neighbor_edges.resize(adj.neighbors.size());
    parallel_for_ranges(int64_t(0), nf, int64_t(4096), [&](const IndexRange<int64_t>& range) {
      for (int64_t f = range.begin(); f < range.end(); ++f) {
        std::array<int32_t, 3> edges;
        const int n = face_distinct_edges(f, edges);
        const size_t lo = size_t(adj.neighbor_offsets[size_t(f)]);
        size_t fill = lo;
        for (int k = 0; k < n; ++k) {
          const int32_t e = edges[size_t(k)];
          for (int64_t q = adj.edge_face_offsets[size_t(e)];
               q < adj.edge_face_offsets[size_t(e) + 1]; ++q) {
            const int32_t g = adj.edge_faces[size_t(q)];
            if (g == f) {
              continue;
            }
            // insert (g, e) in order
            size_t t = fill++;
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

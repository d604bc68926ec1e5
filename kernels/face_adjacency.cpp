// SPDX-License-Identifier: GPL-3.0-or-later
#include "kernels/face_adjacency.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <memory>
#include <mutex>
#include <numeric>
#include <stdexcept>
#include <utility>
#include <vector>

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

// a face side as a walk finds it: its place 3 f + k, its edge, and the other face of that edge
// where the edge is of two sides of two faces (else -1)
struct SideEdge {
  int32_t side, edge, other;
};

// the edges of a run of vertices, numbered from 0 within the run
struct EdgeRun {
  std::vector<std::array<int32_t, 2>> edge_vertices;
  std::vector<int32_t> edge_faces;
  // one past each edge's faces, from the run's start (the first run's led by its start, 0)
  std::vector<int64_t> edge_face_offsets;
  // the face sides given an edge, where the run's edges are not yet the global ones, by the
  // block of faces they lie in (set block by block once the runs are laid end to end)
  std::vector<std::vector<SideEdge>> sides;

  // room for the edges of n sides: each side is of one edge and one edge face at most
  void reserve(int64_t n) {
    edge_vertices.reserve(size_t(n) / 2 + 64);
    edge_faces.reserve(size_t(n) + 64);
    edge_face_offsets.reserve(size_t(n) / 2 + 64);
  }
};

// The edges (a, b), b > a, of the vertices a in [v0, v1), in (a, b) order, appended to run, and
// the edge and other face of each face side: into face_edges and side_other where the run is the
// first (its numbers are then the global ones), else into run.sides, by blocks of `block_sides`
// sides (no room kept ahead: a run's sides mostly fall in a few blocks). SV lists the sides 3 f + k
// that each vertex owns (the sides (F(f, k), F(f, k + 1)) whose lower vertex it is), ascending:
// each as its other vertex b and its place, b << 32 | 3 f + k, sorted by insertion (a vertex has
// few), then grouped into edges; the faces of an edge come out ascending, a face that repeats a
// vertex (two sides on one edge) once.
void walk_vertices(const cs_di& SV, const MatX3i& F, int64_t v0, int64_t v1, bool first_run,
                   int64_t block_sides, EdgeRun& run, std::vector<int32_t>& face_edges,
                   std::vector<int32_t>& side_other) {
  const int64_t nnz = SV.p[SV.n];
  // side s is of edge e, across which lies face g (or -1)
  const auto set_side = [&](int32_t s, int32_t e, int32_t g) {
    if (first_run) {
      face_edges[size_t(s)] = e;
      side_other[size_t(s)] = g;
    } else {
      run.sides[size_t(s / block_sides)].push_back({s, e, g});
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
    // one edge for each b, listing its faces; an edge of two sides of two faces gives each side
    // the other face
    for (size_t t = 0; t < n;) {
      const int32_t b = int32_t(sides[t] >> 32);
      const int32_t e = static_cast<int32_t>(run.edge_vertices.size());
      run.edge_vertices.push_back({static_cast<int32_t>(a), b});
      size_t t1 = t + 1;
      while (t1 < n && int32_t(sides[t1] >> 32) == b) {
        ++t1;
      }
      const int32_t s0 = int32_t(uint32_t(sides[t])), f0 = s0 / 3;
      if (t1 == t + 2 && int32_t(uint32_t(sides[t + 1])) / 3 != f0) {
        const int32_t s1 = int32_t(uint32_t(sides[t + 1])), f1 = s1 / 3;
        run.edge_faces.push_back(f0);
        run.edge_faces.push_back(f1);
        set_side(s0, e, f1);
        set_side(s1, e, f0);
      } else {
        int32_t last_face = -1;
        for (size_t u = t; u < t1; ++u) {
          const int32_t s = int32_t(uint32_t(sides[u]));
          const int32_t f = s / 3;
          if (f != last_face) {
            run.edge_faces.push_back(f);  // (a face repeating a vertex has two sides here)
            last_face = f;
          }
          set_side(s, e, -1);
        }
      }
      t = t1;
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

  // The edges, walked in runs of vertices. One thread walks all the vertices in one run. Where
  // the pool has threads, the first run starts at vertex 0 and walks a block of vertices at a
  // time; a thread with nothing else to do takes the upper half (by sides) of the vertices the
  // largest run has left, as a run of its own, and so on until none has many left: the runs
  // follow the threads as they come free (on two threads the other one is first busy with the
  // faces' planes), not a split fixed in advance. Each run numbers its own edges; the runs' edges
  // are then laid end to end by their first vertices. The first run sets its face sides in
  // place (its numbers are the global ones); the others keep theirs by blocks of faces, set one
  // block at a time, each block by one thread, once the runs are laid end to end (set in place
  // at once, the sides of the runs would share cache lines, which the threads then take from
  // each other: on two vCPUs without a shared cache, 1.3x slower on the kitchen). The edges
  // come out the same however the runs fell, in (first vertex, second vertex) order. Each face
  // side also gets the other face of its edge where the edge is of two faces, so that the dual
  // graph is read off the sides (most faces) without looking the edges up
  const int64_t nnz = SV->p[num_vertices];
  // (the fewest sides a run is split off with)
  constexpr int64_t kMinRunSides = 4096;
  // the blocks: up to 64 ranges of faces, of at least kFacesPerRange faces (but the last) and a
  // multiple of 16 (whole cache lines of face_edges); the dual graph's pass below goes in ranges
  // of that many faces too
  constexpr int64_t kFacesPerRange = 2048;
  const int64_t num_blocks = std::clamp<int64_t>(nf / kFacesPerRange, 1, 64);
  const int64_t faces_per_block = ((nf + num_blocks - 1) / num_blocks + 15) / 16 * 16;
  std::vector<int32_t> side_other(static_cast<size_t>(ns), -1);
  // a run: its first vertex, and (packed) the next vertex it walks and the vertex it stops at
  struct Run {
    int64_t first = 0;
    std::atomic<uint64_t> next_stop{0};
    EdgeRun edges;
  };
  const auto pack = [](int64_t next, int64_t stop) {
    return uint64_t(next) | (uint64_t(stop) << 32);
  };
  constexpr int kMaxRuns = 64;
  std::unique_ptr<Run[]> runs = std::make_unique<Run[]>(kMaxRuns);
  int num_runs = 1;
  runs[0].next_stop.store(pack(0, num_vertices));
  runs[0].edges.reserve(nnz);
  runs[0].edges.edge_face_offsets.push_back(0);  // (the first run's offsets become the adjacency's)
  // walk a run a block of vertices at a time, to wherever its stop is when it gets there
  constexpr int64_t kBlockVertices = 256;
  const auto walk_run = [&](Run& run) {
    uint64_t state = run.next_stop.load();
    for (;;) {
      const int64_t next = int64_t(uint32_t(state)), stop = int64_t(state >> 32);
      if (next >= stop) {
        return;
      }
      const int64_t end = std::min(stop, next + kBlockVertices);
      if (run.next_stop.compare_exchange_weak(state, pack(end, stop))) {
        walk_vertices(*SV, F, next, end, run.first == 0, 3 * faces_per_block, run.edges,
                      adj.face_edges, side_other);
        state = run.next_stop.load();
      }
    }
  };
  if (parallel_threads() == 1 || nnz < 2 * kMinRunSides) {
    walk_run(runs[0]);
  } else {
    std::mutex take_mutex;
    // a new run: the upper half of the vertices the largest run has left, or -1 when no run has
    // 2 kMinRunSides sides left (or the runs are kMaxRuns)
    const auto take = [&]() -> int {
      const std::lock_guard<std::mutex> lock(take_mutex);
      while (num_runs < kMaxRuns) {
        int largest = -1;
        uint64_t largest_state = 0;
        int64_t largest_sides = 2 * kMinRunSides - 1;
        for (int r = 0; r < num_runs; ++r) {
          const uint64_t state = runs[size_t(r)].next_stop.load();
          const int64_t sides = SV->p[state >> 32] - SV->p[uint32_t(state)];
          if (sides > largest_sides) {
            largest = r;
            largest_state = state;
            largest_sides = sides;
          }
        }
        if (largest < 0) {
          return -1;
        }
        const int64_t next = int64_t(uint32_t(largest_state)), stop = int64_t(largest_state >> 32);
        const int64_t middle =
            std::lower_bound(SV->p + next, SV->p + stop, (SV->p[next] + SV->p[stop]) / 2) - SV->p;
        // (the run may have walked on meanwhile: then look again)
        if (middle > next && middle < stop &&
            runs[size_t(largest)].next_stop.compare_exchange_strong(largest_state,
                                                                    pack(next, middle))) {
          Run& run = runs[size_t(num_runs)];
          run.first = middle;
          run.next_stop.store(pack(middle, stop));
          run.edges.reserve(SV->p[stop] - SV->p[middle]);
          run.edges.sides.resize(size_t(num_blocks));
          return num_runs++;
        }
      }
      return -1;
    };
    // each thread: the first run (one of them), then runs taken while there are
    parallel_for(0, int(parallel_threads()), [&](int t) {
      if (t == 0) {
        walk_run(runs[0]);
      }
      for (int r = take(); r >= 0; r = take()) {
        walk_run(runs[size_t(r)]);
      }
    });
  }
  // the runs by their first vertices, and where each one's edges and edge faces start
  std::vector<int> by_first(static_cast<size_t>(num_runs));
  std::iota(by_first.begin(), by_first.end(), 0);
  std::sort(by_first.begin(), by_first.end(),
            [&](int a, int b) { return runs[size_t(a)].first < runs[size_t(b)].first; });
  std::vector<int64_t> edge_start(size_t(num_runs) + 1, 0), face_start(size_t(num_runs) + 1, 0);
  for (size_t k = 0; k < size_t(num_runs); ++k) {
    const EdgeRun& run = runs[size_t(by_first[k])].edges;
    edge_start[k + 1] = edge_start[k] + int64_t(run.edge_vertices.size());
    face_start[k + 1] = face_start[k] + int64_t(run.edge_faces.size());
  }
  SV.reset();

  // the first run's arrays become the adjacency's (its numbers are the global ones, and it kept
  // room for all the edges), the others' are copied after them
  EdgeRun& first_run = runs[0].edges;
  adj.edge_vertices = std::move(first_run.edge_vertices);
  adj.edge_faces = std::move(first_run.edge_faces);
  adj.edge_face_offsets = std::move(first_run.edge_face_offsets);
  if (num_runs > 1) {
    adj.edge_vertices.resize(size_t(edge_start.back()));
    adj.edge_faces.resize(size_t(face_start.back()));
    adj.edge_face_offsets.resize(size_t(edge_start.back()) + 1);
    parallel_for(int64_t(1), int64_t(num_runs), [&](int64_t k) {
      EdgeRun& run = runs[size_t(by_first[size_t(k)])].edges;
      const int64_t e0 = edge_start[size_t(k)], q0 = face_start[size_t(k)];
      std::copy(run.edge_vertices.begin(), run.edge_vertices.end(), adj.edge_vertices.begin() + e0);
      std::copy(run.edge_faces.begin(), run.edge_faces.end(), adj.edge_faces.begin() + q0);
      for (size_t e = 0; e < run.edge_face_offsets.size(); ++e) {
        adj.edge_face_offsets[size_t(e0) + e + 1] = q0 + run.edge_face_offsets[e];
      }
      run.edge_vertices = {};
      run.edge_faces = {};
      run.edge_face_offsets = {};
    });
  }

  // the dual graph, face by face in parallel: each face's neighbours are the other faces of its
  // distinct edges. First their number, then (after the offsets) the neighbours themselves, in
  // (neighbour, edge) order so the graph does not depend on edge order. A face whose three sides
  // each have an other face (most faces) is read off its sides, without a branch: which side
  // comes first is a coin toss on scanned meshes
  const auto valence = [&](int32_t e) { return adj.edge_valence(size_t(e)); };
  const auto interior = [&](int64_t f) {
    const int32_t* o = &side_other[size_t(3 * f)];
    return o[0] >= 0 && o[1] >= 0 && o[2] >= 0;
  };
  adj.neighbor_offsets.resize(static_cast<size_t>(nf + 1));
  adj.neighbor_offsets[0] = 0;
  // the number of neighbours of the faces [f0, f1)
  const auto count_neighbors = [&](int64_t f0, int64_t f1) {
    for (int64_t f = f0; f < f1; ++f) {
      int64_t count = 3;
      if (!interior(f)) {
        std::array<int32_t, 3> edges;
        const int n = distinct_edges(adj.face_edges, f, edges);
        count = 0;
        for (int j = 0; j < n; ++j) {
          count += valence(edges[size_t(j)]) - 1;
        }
      }
      adj.neighbor_offsets[size_t(f + 1)] = count;
    }
  };
  if (num_runs == 1) {
    count_neighbors(0, nf);
  } else {
    // each block's sides from the later runs, then its faces' neighbour counts
    parallel_for(int64_t(0), num_blocks, [&](int64_t b) {
      for (size_t k = 1; k < size_t(num_runs); ++k) {
        const int32_t e0 = int32_t(edge_start[k]);
        for (const SideEdge& x : runs[size_t(by_first[k])].edges.sides[size_t(b)]) {
          adj.face_edges[size_t(x.side)] = x.edge + e0;
          side_other[size_t(x.side)] = x.other;
        }
      }
      count_neighbors(std::min(nf, b * faces_per_block), std::min(nf, (b + 1) * faces_per_block));
    });
  }
  runs.reset();
  for (int64_t f = 0; f < nf; ++f) {
    adj.neighbor_offsets[size_t(f + 1)] += adj.neighbor_offsets[size_t(f)];
  }
  adj.neighbors.resize(static_cast<size_t>(adj.neighbor_offsets.back()));
  adj.neighbor_edges.resize(adj.neighbors.size());
  parallel_for_ranges(int64_t(0), nf, kFacesPerRange, [&](const IndexRange<int64_t>& range) {
    for (int64_t f = range.begin(); f < range.end(); ++f) {
      const size_t lo = size_t(adj.neighbor_offsets[size_t(f)]);
      if (interior(f)) {
        // the other face across each side, as (face, edge) keys, sorted by a network of swaps
        std::array<uint64_t, 3> key;
        for (size_t k = 0; k < 3; ++k) {
          key[k] = (uint64_t(uint32_t(side_other[size_t(3 * f) + k])) << 32) |
                   uint32_t(adj.face_edges[size_t(3 * f) + k]);
        }
        // (a swap by a mask: GCC makes std::min and std::max here into branches, which a
        // scanned mesh's random order mispredicts half the time)
        const auto order = [&](size_t i, size_t j) {
          const uint64_t swap = (key[i] ^ key[j]) & (uint64_t(0) - uint64_t(key[j] < key[i]));
          key[i] ^= swap;
          key[j] ^= swap;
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

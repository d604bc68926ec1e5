// SPDX-License-Identifier: GPL-3.0-or-later
#include "kernels/face_adjacency.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <map>
#include <numeric>
#include <random>
#include <set>
#include <stdexcept>

#include "tests/kernels/test_meshes.h"

namespace plinth {
namespace {

TEST(FaceAdjacency, CubeHasEighteenManifoldEdges) {
  MatX3d V;
  MatX3i F;
  test::unit_cube(V, F);
  const FaceAdjacency adj = face_adjacency(F, V.rows());
  ASSERT_EQ(adj.num_edges(), 18u);
  for (size_t e = 0; e < adj.num_edges(); ++e) {
    EXPECT_EQ(adj.edge_valence(e), 2);
    EXPECT_LT(adj.edge_vertices[e][0], adj.edge_vertices[e][1]);
  }
  // every triangle of a closed mesh has three neighbours
  for (int f = 0; f < 12; ++f) {
    EXPECT_EQ(adj.neighbor_offsets[size_t(f + 1)] - adj.neighbor_offsets[size_t(f)], 3);
  }
}

TEST(FaceAdjacency, FinIsMarkedNonManifold) {
  // three triangles on the edge (0, 1), and one apart
  MatX3d V = MatX3d::Zero(6, 3);
  MatX3i F(4, 3);
  F << 0, 1, 2, 1, 0, 3, 0, 1, 4, 2, 3, 5;
  const FaceAdjacency adj = face_adjacency(F, V.rows());
  int nonmanifold = 0;
  for (size_t e = 0; e < adj.num_edges(); ++e) {
    if (adj.edge_valence(e) >= 3) {
      ++nonmanifold;
      EXPECT_EQ(adj.edge_vertices[e], (std::array<int32_t, 2>{0, 1}));
    }
  }
  EXPECT_EQ(nonmanifold, 1);
  // face 0's neighbours are the other two fin faces, reached across the fin edge
  const std::vector<int32_t> n0(adj.neighbors.begin() + adj.neighbor_offsets[0],
                                adj.neighbors.begin() + adj.neighbor_offsets[1]);
  EXPECT_EQ(n0, (std::vector<int32_t>{1, 2}));
}

// adj against a reference built from a map of every undirected edge to its faces: the edges
// in (lower, higher) vertex order with their faces, each side's edge, and each face's
// neighbours, ascending with the edge they are reached across
void expect_matches_edge_map(const MatX3i& F, const FaceAdjacency& adj) {
  // reference: every undirected edge and its faces, from a map
  std::map<std::pair<int, int>, std::set<int>> ref;
  for (int f = 0; f < F.rows(); ++f) {
    for (int k = 0; k < 3; ++k) {
      const int a = F(f, k), b = F(f, (k + 1) % 3);
      if (a != b) {
        ref[{std::min(a, b), std::max(a, b)}].insert(f);
      }
    }
  }
  ASSERT_EQ(adj.num_edges(), ref.size());
  size_t e = 0;
  for (const auto& [key, faces] : ref) {
    EXPECT_EQ(adj.edge_vertices[e][0], key.first);
    EXPECT_EQ(adj.edge_vertices[e][1], key.second);
    const std::set<int> got(adj.edge_faces.begin() + adj.edge_face_offsets[e],
                            adj.edge_faces.begin() + adj.edge_face_offsets[e + 1]);
    EXPECT_EQ(got, faces);
    ++e;
  }
  // face_edges points back at the edge of each side; the degenerate side has none
  for (int f = 0; f < F.rows(); ++f) {
    for (int k = 0; k < 3; ++k) {
      const int32_t edge = adj.face_edges[size_t(3 * f + k)];
      const int a = F(f, k), b = F(f, (k + 1) % 3);
      if (a == b) {
        EXPECT_EQ(edge, -1);
      } else {
        ASSERT_GE(edge, 0);
        EXPECT_EQ(adj.edge_vertices[size_t(edge)][0], std::min(a, b));
        EXPECT_EQ(adj.edge_vertices[size_t(edge)][1], std::max(a, b));
      }
    }
  }
  // each face's neighbours: ascending, each across an edge of both, and all the faces that
  // share an edge with it
  std::vector<std::set<std::pair<int, int>>> expected_of(size_t(F.rows()));  // (neighbour, edge)
  for (size_t e2 = 0; e2 < adj.num_edges(); ++e2) {
    for (int64_t q = adj.edge_face_offsets[e2]; q < adj.edge_face_offsets[e2 + 1]; ++q) {
      for (int64_t r = adj.edge_face_offsets[e2]; r < adj.edge_face_offsets[e2 + 1]; ++r) {
        if (q != r) {
          expected_of[size_t(adj.edge_faces[size_t(q)])].insert(
              {adj.edge_faces[size_t(r)], int(e2)});
        }
      }
    }
  }
  for (int f = 0; f < F.rows(); ++f) {
    const std::set<std::pair<int, int>>& expected = expected_of[size_t(f)];
    std::vector<std::pair<int, int>> got;
    for (int64_t q = adj.neighbor_offsets[size_t(f)]; q < adj.neighbor_offsets[size_t(f + 1)];
         ++q) {
      got.emplace_back(adj.neighbors[size_t(q)], adj.neighbor_edges[size_t(q)]);
    }
    EXPECT_TRUE(std::is_sorted(got.begin(), got.end())) << "face " << f;
    const std::set<std::pair<int, int>> got_set(got.begin(), got.end());
    EXPECT_EQ(got_set, expected) << "face " << f;
    EXPECT_EQ(got.size(), expected.size()) << "face " << f;
  }
}

// a and b hold the same arrays
void expect_same_arrays(const FaceAdjacency& a, const FaceAdjacency& b) {
  EXPECT_EQ(a.edge_vertices, b.edge_vertices);
  EXPECT_EQ(a.edge_face_offsets, b.edge_face_offsets);
  EXPECT_EQ(a.edge_faces, b.edge_faces);
  EXPECT_EQ(a.face_edges, b.face_edges);
  EXPECT_EQ(a.neighbor_offsets, b.neighbor_offsets);
  EXPECT_EQ(a.neighbors, b.neighbors);
  EXPECT_EQ(a.neighbor_edges, b.neighbor_edges);
}

TEST(FaceAdjacency, MatchesAnEdgeMapOnAGrid) {
  // a 20 x 20 grid of quads split into triangles, with a few faces repeating a vertex
  const int n = 20;
  MatX3i F = test::grid_faces(n);
  F.conservativeResize(F.rows() + 2, 3);
  F.row(F.rows() - 2) << 5, 5, 6;  // the lower vertex repeated
  F.row(F.rows() - 1) << 7, 8, 8;  // the higher vertex repeated
  expect_matches_edge_map(F, face_adjacency(F, (n + 1) * (n + 1)));
}

TEST(FaceAdjacency, MatchesAnEdgeMapOnALargeSoupForAnyThreadCount) {
  // 40,000 random faces on 3,000 vertices: edges of one to many faces, faces repeating a
  // vertex and faces listed twice
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> vertex(0, 2999);
  const int nf = 40000;
  MatX3i F(nf, 3);
  for (int f = 0; f < nf; ++f) {
    const int a = vertex(rng);
    // neighbours of a (so edges repeat), now and then a repeated vertex
    const int b = (a + 1 + int(rng() % 5)) % 3000;
    const int c = rng() % 50 == 0 ? b : (a + 2 + int(rng() % 7)) % 3000;
    F.row(f) << a, b, c;
    if (f > 0 && rng() % 100 == 0) {
      F.row(f) = F.row(f - 1);
    }
  }
  const FaceAdjacency two = face_adjacency(F, 3000);
  expect_matches_edge_map(F, two);
  int64_t many = 0;
  for (size_t e = 0; e < two.num_edges(); ++e) {
    many += two.edge_valence(e) >= 3 ? 1 : 0;
  }
  EXPECT_GT(many, 1000);  // the soup has non-manifold edges to spare
  // the same arrays on one thread
  tbb::global_control one_thread(tbb::global_control::max_allowed_parallelism, 1);
  const FaceAdjacency one = face_adjacency(F, 3000);
  expect_same_arrays(one, two);
}

TEST(FaceAdjacency, MatchesAnEdgeMapOnALargeGridForAnyThreadCount) {
  // a grid of 28,800 faces (walked in many runs and set in many blocks where the pool has
  // threads), most faces of three edges of two faces each, with the cases around them: a face
  // repeating a vertex on a border edge (that edge then has three sides of two faces), one on an
  // inner edge, a border face listed twice (two of its edges then have three faces, its border
  // edge two sides of two faces), and faces at the grid's last vertices
  const int n = 120;
  MatX3i F = test::grid_faces(n);
  const int last = (n + 1) * (n + 1) - 1;
  const int extra[][3] = {{0, 1, 0},
                          {n + 2, n + 3, n + 2},
                          {2 * n, 2 * n + 1, 2 * n + 1},
                          {last - 1, last, last - n - 1}};
  const Eigen::Index nf = F.rows();
  F.conservativeResize(nf + 5, 3);
  for (int i = 0; i < 4; ++i) {
    F.row(nf + i) << extra[i][0], extra[i][1], extra[i][2];
  }
  F.row(nf + 4) = F.row(2);  // (face 2 has the border edge (1, 2))
  const FaceAdjacency two = face_adjacency(F, last + 1);
  expect_matches_edge_map(F, two);
  tbb::global_control one_thread(tbb::global_control::max_allowed_parallelism, 1);
  const FaceAdjacency one = face_adjacency(F, last + 1);
  expect_same_arrays(one, two);
}

TEST(FaceAdjacency, RunsTakenByEightThreadsGiveTheArraysOfOne) {
  // a grid of 80,000 faces with its vertices numbered at random (so a run's face sides lie all
  // over the arrays), walked by eight threads on however many cores: the runs then fall
  // differently at every call, each thread taking half of what a run has left as it comes free,
  // and the arrays must still be those of one thread
  const int n = 200;
  const int num_vertices = (n + 1) * (n + 1);
  std::vector<int> perm(static_cast<size_t>(num_vertices));
  std::iota(perm.begin(), perm.end(), 0);
  std::shuffle(perm.begin(), perm.end(), std::mt19937(5));
  MatX3i F = test::grid_faces(n);
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    for (int k = 0; k < 3; ++k) {
      F(f, k) = perm[size_t(F(f, k))];
    }
  }
  FaceAdjacency one;
  {
    tbb::global_control one_thread(tbb::global_control::max_allowed_parallelism, 1);
    one = face_adjacency(F, num_vertices);
  }
  expect_matches_edge_map(F, one);
  tbb::global_control eight(tbb::global_control::max_allowed_parallelism, 8);
  tbb::task_arena arena(8);
  for (int call = 0; call < 8; ++call) {
    FaceAdjacency many;
    arena.execute([&] { many = face_adjacency(F, num_vertices); });
    expect_same_arrays(one, many);
  }
}

TEST(FaceAdjacency, VertexIdsPastThirtyOneBitsAreRefused) {
  // (CXSparse's int form numbers the incidence's rows, the vertices and one row past them, in
  // 32 bits)
  MatX3d V;
  MatX3i F;
  test::unit_cube(V, F);
  EXPECT_THROW(face_adjacency(F, int64_t(1) << 31), std::invalid_argument);
  EXPECT_THROW(face_adjacency(F, (int64_t(1) << 31) - 1), std::invalid_argument);
}

}  // namespace
}  // namespace plinth

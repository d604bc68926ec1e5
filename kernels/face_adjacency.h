// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "kernels/mesh_types.h"

namespace plinth {

/// Edges of a triangle mesh and the dual graph (faces joined across shared edges).
///
/// Edges are the unique undirected vertex pairs of the faces, sorted by (min vertex, max vertex).
/// An edge with one face is a border edge, with two a manifold edge, with three or more a
/// non-manifold edge. The dual graph joins every pair of faces that share an edge; neighbours
/// across a non-manifold edge are kept and marked through `neighbor_edges`.
struct FaceAdjacency {
  std::vector<std::array<int32_t, 2>> edge_vertices;  ///< #E by 2, first < second
  std::vector<int64_t> edge_face_offsets;             ///< #E+1 offsets into edge_faces
  std::vector<int32_t> edge_faces;                    ///< faces of each edge, ascending
  std::vector<int32_t> face_edges;  ///< #F by 3: edge of (f[k], f[(k+1)%3]), -1 where degenerate
  std::vector<int64_t> neighbor_offsets;  ///< #F+1 offsets into neighbors (the dual graph, CSR)
  std::vector<int32_t> neighbors;         ///< neighbouring faces of each face, ascending
  std::vector<int32_t> neighbor_edges;    ///< the edge each neighbour is reached across

  /// Number of faces on edge e.
  int64_t edge_valence(size_t e) const { return edge_face_offsets[e + 1] - edge_face_offsets[e]; }
  /// Number of unique edges.
  size_t num_edges() const { return edge_vertices.size(); }
};

/// Build the edges and the dual graph of a triangle mesh.
///
/// Uses an incidence matrix through CXSparse (its 32-bit `cs_di` form): each face side
/// (F(f, k), F(f, k + 1)) is a column holding its lower vertex, and the transpose lists the sides
/// each vertex owns; each vertex then sorts its sides by their other vertex to enumerate each
/// edge once, with its faces; an edge of two faces gives each of its two sides the other face,
/// so that the dual graph reads most faces' neighbours off their sides. This costs O(F log d) for
/// vertex degree d, and avoids the sparse product F·Fᵀ. (Walking the transpose of the face-vertex
/// incidence Fᵀ instead, as before, met each side from both of its vertices, keeping it at one: 28%
/// slower on the YCB mug.) On the parallel pool the vertices are walked in runs that threads split
/// off one another as they come free (a thread takes the upper half of what the largest run has
/// left), and the dual graph is built face by face; the arrays are the same for any number of
/// threads and however the runs fell.
///
/// F: #F by 3 vertex indices in [0, num_vertices), fewer than 2^29 faces and 2^31 - 1 vertices
/// (else std::invalid_argument: face sides, edges and vertices are numbered in 32-bit integers).
/// Faces that repeat a vertex get -1 for the degenerate edge and still join the dual graph through
/// their other edges.
FaceAdjacency face_adjacency(const MatX3i& F, int64_t num_vertices);

}  // namespace plinth

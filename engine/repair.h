// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstdint>
#include <vector>

#include "engine/mesh.h"
#include "kernels/face_adjacency.h"
#include "kernels/orient_faces.h"

namespace plinth {

/// What repair_mesh changed; every count is zero for a clean mesh.
struct RepairReport {
  int64_t welded_vertices = 0;  ///< border vertices merged into an earlier one within tolerance
  int64_t unreferenced_vertices = 0;  ///< vertices no face uses, removed
  int64_t degenerate_faces = 0;       ///< faces repeating a vertex (in the file or after welding)
  /// faces of (numerically) zero area with three distinct vertices: kept, since dropping them
  /// would open cracks in closed surfaces; later stages give them no weight
  int64_t zero_area_faces = 0;
  int64_t duplicate_faces = 0;  ///< faces on the same three vertices as an earlier one
  /// pairs of opposite faces that welding put on the same three vertices (a zero-volume fold
  /// left by collapsing a zero-length edge): both faces are dropped, counted here
  int64_t folded_faces = 0;
  int64_t flipped_faces = 0;          ///< faces whose winding was reversed
  int64_t orientation_conflicts = 0;  ///< manifold edges no orientation could make agree
  int64_t polygons_split = 0;         ///< file polygons of more than three vertices triangulated
};

/// Topology of a repaired mesh, kept for the measurements and later stages.
struct RepairedTopology {
  FaceAdjacency adjacency;
  OrientResult orientation;
};

/// Weld, drop degenerate and duplicate faces, drop unreferenced vertices, and orient.
///
/// Welding joins only vertices on border edges (edges with one face): that closes the cracks of
/// triangle soups, seams and STL files, and never pinches a surface that is already manifold
/// (distinct vertices closer than the tolerance inside a closed scan stay distinct).
///
/// Duplicates: faces on the same vertices in the input (a double-sided sheet, a repeated face)
/// keep their first copy. Faces that only welding puts on the same vertices keep one copy per
/// winding in excess: two opposite ones are a fold left by collapsing a zero-length edge (scans
/// have such needles) and both go, which keeps the surface closed and manifold.
///
/// Vertices of different parts are never welded together (merge parts before calling to weld
/// across them). Faces keep their input order among the survivors, with face_source and
/// face_part carried along. weld_tolerance: metres, >= 0.
RepairedTopology repair_mesh(Mesh& mesh, double weld_tolerance, RepairReport& report);

/// Whether each vertex lies on a border edge: #V flags (vertices no face uses are not).
std::vector<uint8_t> border_vertices(const FaceAdjacency& adjacency, int64_t num_vertices);

}  // namespace plinth

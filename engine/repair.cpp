// SPDX-License-Identifier: GPL-3.0-or-later
#include "engine/repair.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <unordered_map>
#include <unordered_set>

#include "kernels/mesh_integrals.h"
#include "kernels/weld_vertices.h"

namespace plinth {
namespace {

// keep the faces marked in `keep`, with their provenance
void keep_faces(Mesh& mesh, const std::vector<uint8_t>& keep) {
  Eigen::Index out = 0;
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
    if (keep[size_t(f)]) {
      mesh.F.row(out) = mesh.F.row(f);
      mesh.face_source[size_t(out)] = mesh.face_source[size_t(f)];
      mesh.face_part[size_t(out)] = mesh.face_part[size_t(f)];
      ++out;
    }
  }
  mesh.F.conservativeResize(out, 3);
  mesh.face_source.resize(size_t(out));
  mesh.face_part.resize(size_t(out));
}

struct TripleHash {
  size_t operator()(const std::array<int32_t, 3>& t) const {
    return (size_t(uint32_t(t[0])) * 73856093u) ^ (size_t(uint32_t(t[1])) * 19349663u) ^
           (size_t(uint32_t(t[2])) * 83492791u);
  }
};

}  // namespace

RepairedTopology repair_mesh(Mesh& mesh, double weld_tolerance, RepairReport& report) {
  const Eigen::Index nv = mesh.V.rows();

  // faces repeating an earlier face's input vertices: keep the first
  {
    std::vector<uint8_t> keep(size_t(mesh.F.rows()), 1);
    std::unordered_set<std::array<int32_t, 3>, TripleHash> seen;
    seen.reserve(size_t(mesh.F.rows()));
    for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
      std::array<int32_t, 3> t = {mesh.F(f, 0), mesh.F(f, 1), mesh.F(f, 2)};
      std::sort(t.begin(), t.end());
      if (t[0] != t[1] && t[1] != t[2] && !seen.insert(t).second) {
        keep[size_t(f)] = 0;
        ++report.duplicate_faces;
      }
    }
    keep_faces(mesh, keep);
  }

  // weld border vertices within each part: a vertex's part is that of the faces using it
  const std::vector<uint8_t> border = border_vertices(face_adjacency(mesh.F, nv), nv);
  std::vector<int32_t> vertex_part(size_t(nv), -1);
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
    for (int k = 0; k < 3; ++k) {
      const int32_t v = mesh.F(f, k);
      vertex_part[size_t(v)] = border[size_t(v)] ? mesh.face_part[size_t(f)] : -1;
    }
  }
  std::vector<int32_t> old_to_new(size_t(nv), -1);
  MatX3d welded(nv, 3);
  Eigen::Index next = 0;
  const int32_t num_parts = static_cast<int32_t>(std::max<size_t>(1, mesh.part_names.size()));
  for (int32_t part = -1; part < num_parts; ++part) {
    // gather this part's border vertices (part -1: all others, which stay as they are)
    std::vector<int32_t> ids;
    for (Eigen::Index v = 0; v < nv; ++v) {
      if (vertex_part[size_t(v)] == part) {
        ids.push_back(static_cast<int32_t>(v));
      }
    }
    if (ids.empty()) {
      continue;
    }
    MatX3d P(static_cast<Eigen::Index>(ids.size()), 3);
    for (size_t k = 0; k < ids.size(); ++k) {
      P.row(static_cast<Eigen::Index>(k)) = mesh.V.row(ids[k]);
    }
    WeldResult w;
    if (part < 0) {
      w.V = P;
      for (size_t k = 0; k < ids.size(); ++k) {
        w.old_to_new.push_back(static_cast<int32_t>(k));
      }
    } else {
      w = weld_vertices(P, weld_tolerance);
    }
    for (size_t k = 0; k < ids.size(); ++k) {
      old_to_new[size_t(ids[k])] = static_cast<int32_t>(next + w.old_to_new[k]);
    }
    welded.middleRows(next, w.V.rows()) = w.V;
    next += w.V.rows();
  }
  report.welded_vertices += nv - next;
  welded.conservativeResize(next, 3);
  mesh.V = std::move(welded);
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
    for (int k = 0; k < 3; ++k) {
      mesh.F(f, k) = old_to_new[size_t(mesh.F(f, k))];
    }
  }

  // drop faces that repeat a vertex; count (and keep) those with no area
  const double diag2 =
      mesh.V.rows() ? (mesh.V.colwise().maxCoeff() - mesh.V.colwise().minCoeff()).squaredNorm()
                    : 0.0;
  const Eigen::VectorXd areas = triangle_areas(mesh.V, mesh.F);
  std::vector<uint8_t> keep(size_t(mesh.F.rows()), 1);
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
    if (mesh.F(f, 0) == mesh.F(f, 1) || mesh.F(f, 1) == mesh.F(f, 2) ||
        mesh.F(f, 2) == mesh.F(f, 0)) {
      keep[size_t(f)] = 0;
      ++report.degenerate_faces;
    } else if (areas[f] <= 1e-14 * diag2) {
      ++report.zero_area_faces;
    }
  }

  // faces that welding put on the same vertices: opposite windings cancel in pairs (a fold),
  // and of what is left one copy stays
  std::unordered_map<std::array<int32_t, 3>, std::vector<int32_t>, TripleHash> groups;
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
    if (keep[size_t(f)]) {
      std::array<int32_t, 3> t = {mesh.F(f, 0), mesh.F(f, 1), mesh.F(f, 2)};
      std::sort(t.begin(), t.end());
      groups[t].push_back(static_cast<int32_t>(f));
    }
  }
  for (auto& [key, faces] : groups) {
    if (faces.size() < 2) {
      continue;
    }
    // winding relative to the sorted order: even rotations are +, odd are -
    std::vector<int32_t> plus, minus;
    std::sort(faces.begin(), faces.end());
    for (int32_t f : faces) {
      const bool even = (mesh.F(f, 0) == key[0] && mesh.F(f, 1) == key[1]) ||
                        (mesh.F(f, 1) == key[0] && mesh.F(f, 2) == key[1]) ||
                        (mesh.F(f, 2) == key[0] && mesh.F(f, 0) == key[1]);
      (even ? plus : minus).push_back(f);
    }
    const size_t pairs = std::min(plus.size(), minus.size());
    std::vector<int32_t>& rest = plus.size() > minus.size() ? plus : minus;
    for (size_t k = 0; k < pairs; ++k) {
      keep[size_t(plus[plus.size() - 1 - k])] = 0;
      keep[size_t(minus[minus.size() - 1 - k])] = 0;
    }
    report.folded_faces += int64_t(2 * pairs);
    // survivors are rest[0 .. rest.size() - pairs): keep the first
    for (size_t k = 1; k < rest.size() - pairs; ++k) {
      keep[size_t(rest[k])] = 0;
      ++report.duplicate_faces;
    }
  }
  keep_faces(mesh, keep);

  // drop vertices no face uses
  std::vector<int32_t> used(size_t(mesh.V.rows()), -1);
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
    for (int k = 0; k < 3; ++k) {
      used[size_t(mesh.F(f, k))] = 0;
    }
  }
  int32_t kept = 0;
  for (Eigen::Index v = 0; v < mesh.V.rows(); ++v) {
    if (used[size_t(v)] == 0) {
      mesh.V.row(kept) = mesh.V.row(v);
      used[size_t(v)] = kept++;
    }
  }
  report.unreferenced_vertices += mesh.V.rows() - kept;
  mesh.V.conservativeResize(kept, 3);
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
    for (int k = 0; k < 3; ++k) {
      mesh.F(f, k) = used[size_t(mesh.F(f, k))];
    }
  }

  // edges, dual graph, and consistent winding
  RepairedTopology topo;
  topo.adjacency = face_adjacency(mesh.F, mesh.V.rows());
  topo.orientation = orient_faces(mesh.V, mesh.F, topo.adjacency);
  report.flipped_faces += topo.orientation.flipped;
  report.orientation_conflicts += topo.orientation.conflicts;
  return topo;
}

std::vector<uint8_t> border_vertices(const FaceAdjacency& adjacency, int64_t num_vertices) {
  std::vector<uint8_t> border(size_t(num_vertices), 0);
  for (size_t e = 0; e < adjacency.num_edges(); ++e) {
    if (adjacency.edge_valence(e) == 1) {
      border[size_t(adjacency.edge_vertices[e][0])] = 1;
      border[size_t(adjacency.edge_vertices[e][1])] = 1;
    }
  }
  return border;
}

}  // namespace plinth

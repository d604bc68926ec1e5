// SPDX-License-Identifier: GPL-3.0-or-later
#include "engine/repair.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>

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

}  // namespace

RepairedTopology repair_mesh(Mesh& mesh, double weld_tolerance, RepairReport& report) {
  const Eigen::Index nv = mesh.V.rows();
  const MatX3i F_in = mesh.F;  // the input indices, to tell file duplicates from weld-made ones

  // bucket the border vertices by part (a vertex's part is that of the faces using it)
  const std::vector<uint8_t> border = border_vertices(face_adjacency(mesh.F, nv), nv);
  const int32_t num_parts = static_cast<int32_t>(std::max<size_t>(1, mesh.part_names.size()));
  std::vector<int32_t> vertex_part(size_t(nv), -1);
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
    for (int k = 0; k < 3; ++k) {
      const int32_t v = mesh.F(f, k);
      vertex_part[size_t(v)] = border[size_t(v)] ? mesh.face_part[size_t(f)] : -1;
    }
  }
  std::vector<int64_t> bucket_start(size_t(num_parts) + 1, 0);
  for (int32_t p : vertex_part) {
    bucket_start[size_t(p + 1)] += p >= 0 ? 1 : 0;
  }
  for (int32_t p = 0; p < num_parts; ++p) {
    bucket_start[size_t(p + 1)] += bucket_start[size_t(p)];
  }
  std::vector<int32_t> bucket(size_t(bucket_start.back()));
  {
    std::vector<int64_t> fill(bucket_start.begin(), bucket_start.end() - 1);
    for (Eigen::Index v = 0; v < nv; ++v) {
      if (vertex_part[size_t(v)] >= 0) {
        bucket[size_t(fill[size_t(vertex_part[size_t(v)])]++)] = static_cast<int32_t>(v);
      }
    }
  }

  // weld each part's border vertices; every other vertex maps to itself
  std::vector<int32_t> old_to_new(static_cast<size_t>(nv));
  for (Eigen::Index v = 0; v < nv; ++v) {
    old_to_new[size_t(v)] = static_cast<int32_t>(v);
  }
  for (int32_t p = 0; p < num_parts; ++p) {
    const int64_t lo = bucket_start[size_t(p)];
    const int64_t hi = bucket_start[size_t(p + 1)];
    MatX3d P(hi - lo, 3);
    for (int64_t k = lo; k < hi; ++k) {
      P.row(k - lo) = mesh.V.row(bucket[size_t(k)]);
    }
    const WeldResult w = weld_vertices(P, weld_tolerance);
    // each vertex maps to the first input vertex of its group, which the weld kept
    std::vector<int32_t> first(size_t(w.V.rows()), -1);
    for (int64_t k = lo; k < hi; ++k) {
      int32_t& rep = first[size_t(w.old_to_new[size_t(k - lo)])];
      if (rep < 0) {
        rep = bucket[size_t(k)];
      } else {
        ++report.welded_vertices;
      }
      old_to_new[size_t(bucket[size_t(k)])] = rep;
    }
  }
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
    for (int k = 0; k < 3; ++k) {
      mesh.F(f, k) = old_to_new[size_t(mesh.F(f, k))];
    }
  }

  // drop faces that repeat a vertex; count (and keep) those with no area
  const double diag2 =
      nv ? (mesh.V.colwise().maxCoeff() - mesh.V.colwise().minCoeff()).squaredNorm() : 0.0;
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

  // group the faces on the same three vertices by sorting their sorted triples
  struct Key {
    std::array<int32_t, 3> t;
    int32_t f;
    bool operator<(const Key& o) const { return t != o.t ? t < o.t : f < o.f; }
  };
  auto sorted_triple = [](const MatX3i& F, Eigen::Index f) {
    std::array<int32_t, 3> t = {F(f, 0), F(f, 1), F(f, 2)};
    std::sort(t.begin(), t.end());
    return t;
  };
  std::vector<Key> keys;
  keys.reserve(size_t(mesh.F.rows()));
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
    if (keep[size_t(f)]) {
      keys.push_back({sorted_triple(mesh.F, f), static_cast<int32_t>(f)});
    }
  }
  std::sort(keys.begin(), keys.end());

  // within a group: file duplicates keep their first copy; of the faces welding brought
  // together, opposite windings cancel in pairs (a fold) and one copy of the rest stays
  std::vector<int32_t> plus, minus;
  for (size_t lo = 0, hi = 0; lo < keys.size(); lo = hi) {
    for (hi = lo + 1; hi < keys.size() && keys[hi].t == keys[lo].t; ++hi) {
    }
    if (hi - lo < 2) {
      continue;
    }
    plus.clear();
    minus.clear();
    for (size_t k = lo; k < hi; ++k) {
      const int32_t f = keys[k].f;
      bool file_duplicate = false;
      for (size_t j = lo; j < k && !file_duplicate; ++j) {
        file_duplicate =
            keep[size_t(keys[j].f)] && sorted_triple(F_in, keys[j].f) == sorted_triple(F_in, f);
      }
      if (file_duplicate) {
        keep[size_t(f)] = 0;
        ++report.duplicate_faces;
        continue;
      }
      // winding relative to the sorted order: even rotations are +, odd are -
      const auto& t = keys[k].t;
      const bool even = (mesh.F(f, 0) == t[0] && mesh.F(f, 1) == t[1]) ||
                        (mesh.F(f, 1) == t[0] && mesh.F(f, 2) == t[1]) ||
                        (mesh.F(f, 2) == t[0] && mesh.F(f, 0) == t[1]);
      (even ? plus : minus).push_back(f);
    }
    const size_t pairs = std::min(plus.size(), minus.size());
    for (size_t k = 0; k < pairs; ++k) {
      keep[size_t(plus[plus.size() - 1 - k])] = 0;
      keep[size_t(minus[minus.size() - 1 - k])] = 0;
    }
    report.folded_faces += int64_t(2 * pairs);
    // survivors are rest[0 .. rest.size() - pairs): keep the first
    const std::vector<int32_t>& rest = plus.size() > minus.size() ? plus : minus;
    for (size_t k = 1; k + pairs < rest.size(); ++k) {
      keep[size_t(rest[k])] = 0;
      ++report.duplicate_faces;
    }
  }
  keep_faces(mesh, keep);

  // drop vertices no face uses
  std::vector<int32_t> used(size_t(nv), -1);
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
    for (int k = 0; k < 3; ++k) {
      used[size_t(mesh.F(f, k))] = 0;
    }
  }
  int32_t kept = 0;
  for (Eigen::Index v = 0; v < nv; ++v) {
    if (used[size_t(v)] == 0) {
      mesh.V.row(kept) = mesh.V.row(v);
      used[size_t(v)] = kept++;
    } else if (old_to_new[size_t(v)] == v) {
      ++report.unreferenced_vertices;  // welded-away vertices are counted as welded
    }
  }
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

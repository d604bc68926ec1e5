// SPDX-License-Identifier: GPL-3.0-or-later
#include "kernels/face_components.h"

#include "kernels/union_find.h"

namespace plinth {

FaceComponents face_components(const FaceAdjacency& adj, int64_t num_faces, bool manifold_only) {
  DisjointSets sets(static_cast<size_t>(num_faces));

  // join the faces of each edge
  for (size_t e = 0; e < adj.num_edges(); ++e) {
    const int64_t lo = adj.edge_face_offsets[e], hi = adj.edge_face_offsets[e + 1];
    if (hi - lo < 2 || (manifold_only && hi - lo != 2)) {
      continue;
    }
    for (int64_t q = lo + 1; q < hi; ++q) {
      sets.unite(adj.edge_faces[size_t(lo)], adj.edge_faces[size_t(q)]);
    }
  }

  // number the components by their lowest face
  FaceComponents out;
  out.component.assign(static_cast<size_t>(num_faces), -1);
  std::vector<int32_t> id(static_cast<size_t>(num_faces), -1);
  for (int32_t f = 0; f < num_faces; ++f) {
    const int32_t r = sets.find(f);
    if (id[size_t(r)] < 0) {
      id[size_t(r)] = out.count++;
    }
    out.component[size_t(f)] = id[size_t(r)];
  }
  return out;
}

}  // namespace plinth

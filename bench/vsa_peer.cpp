// SPDX-License-Identifier: GPL-3.0-or-later
#include "bench/vsa_peer.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Surface_mesh_approximation/approximate_triangle_mesh.h>

namespace plinth::bench {

std::optional<std::vector<int32_t>> vsa_face_proxies(const MatX3d& V, const MatX3i& F,
                                                     size_t proxies) {
  using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
  using Mesh = CGAL::Surface_mesh<Kernel::Point_3>;
  using Face = Mesh::Face_index;

  // the mesh as a Surface_mesh; a face it refuses (non-manifold) means no comparison
  Mesh tm;
  std::vector<Mesh::Vertex_index> vs;
  vs.reserve(size_t(V.rows()));
  for (Eigen::Index v = 0; v < V.rows(); ++v) {
    vs.push_back(tm.add_vertex(Kernel::Point_3(V(v, 0), V(v, 1), V(v, 2))));
  }
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    if (tm.add_face(vs[size_t(F(f, 0))], vs[size_t(F(f, 1))], vs[size_t(F(f, 2))]) ==
        Mesh::null_face()) {
      return std::nullopt;
    }
  }

  // partition only (no output mesh)
  auto proxy_map = tm.add_property_map<Face, std::size_t>("f:proxy", 0).first;
  namespace params = CGAL::parameters;
  CGAL::Surface_mesh_approximation::approximate_triangle_mesh(
      tm, params::max_number_of_proxies(proxies).face_proxy_map(proxy_map));

  // faces were added in order, so face index f is face f
  std::vector<int32_t> out(size_t(F.rows()));
  for (Face f : tm.faces()) {
    out[size_t(f.idx())] = int32_t(proxy_map[f]);
  }
  return out;
}

}  // namespace plinth::bench

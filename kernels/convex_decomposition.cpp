// SPDX-License-Identifier: GPL-3.0-or-later
#include "kernels/convex_decomposition.h"

#include <HACD/hacdHACD.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <limits>
#include <map>
#include <set>
#include <unordered_map>

#include "kernels/convex_hull_3d.h"
#include "kernels/parallel_for.h"
#include "kernels/weld_vertices.h"

namespace plinth {
namespace {

// HACD scales a mesh so that its bounding-box diagonal is 2 * kHacdScale
constexpr double kHacdScale = 1000.0;

// one connected component as a mesh of its own
struct Component {
  std::vector<int32_t> faces;  // rows of the whole mesh's F
  MatX3d V;
  MatX3i F;
};

Component extract(const MatX3d& V, const MatX3i& F, std::vector<int32_t> faces) {
  Component c;
  c.faces = std::move(faces);
  std::unordered_map<int32_t, int32_t> local;
  std::vector<int32_t> order;
  c.F.resize(Eigen::Index(c.faces.size()), 3);
  for (size_t k = 0; k < c.faces.size(); ++k) {
    for (int j = 0; j < 3; ++j) {
      const int32_t v = F(c.faces[k], j);
      auto [it, fresh] = local.try_emplace(v, int32_t(order.size()));
      if (fresh) {
        order.push_back(v);
      }
      c.F(Eigen::Index(k), j) = it->second;
    }
  }
  c.V.resize(Eigen::Index(order.size()), 3);
  for (size_t k = 0; k < order.size(); ++k) {
    c.V.row(Eigen::Index(k)) = V.row(order[k]);
  }
  return c;
}

// whether every face's centroid lies within tol of the surface of the points' hull; flat
// point sets (no hull) count as convex
bool is_convex(const MatX3d& V, const MatX3i& F, double tol) {
  const MatX3i H = convex_hull_3d(V);
  if (H.rows() == 0) {
    return true;
  }
  // the hull's planes, n·x <= d inside
  std::vector<Eigen::Vector3d> n(size_t(H.rows()));
  std::vector<double> d(size_t(H.rows()));
  for (Eigen::Index h = 0; h < H.rows(); ++h) {
    const Eigen::Vector3d a = V.row(H(h, 0)), b = V.row(H(h, 1)), c = V.row(H(h, 2));
    n[size_t(h)] = (b - a).cross(c - a).normalized();
    d[size_t(h)] = n[size_t(h)].dot(a);
  }
  // the depth of each face's centroid below the nearest hull plane
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d c = (V.row(F(f, 0)) + V.row(F(f, 1)) + V.row(F(f, 2))) / 3.0;
    double depth = std::numeric_limits<double>::infinity();
    for (size_t h = 0; h < n.size() && depth > tol; ++h) {
      depth = std::min(depth, d[h] - n[h].dot(c));
    }
    if (depth > tol) {
      return false;
    }
  }
  return true;
}

// HACD's partition of a component's faces, renumbered by first appearance; degenerate faces
// (a repeated vertex), which HACD is not given, join the piece of their first vertex
std::vector<int32_t> hacd_partition(const MatX3d& V, const MatX3i& F, double concavity,
                                    int32_t& count) {
  // the points and the proper triangles
  std::vector<HACD::Vec3<HACD::Real>> P(size_t(V.rows()));
  for (Eigen::Index v = 0; v < V.rows(); ++v) {
    P[size_t(v)] = HACD::Vec3<HACD::Real>(V(v, 0), V(v, 1), V(v, 2));
  }
  std::vector<HACD::Vec3<long>> T;
  std::vector<int32_t> proper;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const int32_t a = F(f, 0), b = F(f, 1), d = F(f, 2);
    if (a != b && b != d && a != d) {
      T.emplace_back(a, b, d);
      proper.push_back(int32_t(f));
    }
  }
  std::vector<int32_t> piece(size_t(F.rows()), 0);
  count = 1;
  if (T.empty()) {
    return piece;
  }

  // the decomposition, with the concavity turned into HACD's normalized units
  const double diag = (V.colwise().maxCoeff() - V.colwise().minCoeff()).norm();
  HACD::HACD hacd;
  hacd.SetPoints(P.data());
  hacd.SetNPoints(P.size());
  hacd.SetTriangles(T.data());
  hacd.SetNTriangles(T.size());
  hacd.SetScaleFactor(kHacdScale);
  hacd.SetConcavity(concavity * 2.0 * kHacdScale / std::max(diag, 1e-12));
  hacd.SetNClusters(1);
  hacd.SetCompacityWeight(0.1);
  hacd.SetVolumeWeight(0.0);
  hacd.SetNVerticesPerCH(100);
  hacd.SetConnectDist(30);
  // concavity measured at face centres and at the surface across from each face too, not only
  // at the vertices (which on a shelf all lie on or near its hull)
  hacd.SetAddExtraDistPoints(true);
  hacd.SetAddNeighboursDistPoints(false);
  hacd.SetAddFacesPoints(true);
  if (!hacd.Compute()) {
    return piece;
  }

  // renumber the clusters by first appearance
  const long* partition = hacd.GetPartition();
  std::unordered_map<long, int32_t> number;
  std::vector<int32_t> vertex_piece(size_t(V.rows()), 0);
  for (size_t t = 0; t < proper.size(); ++t) {
    auto [it, fresh] = number.try_emplace(partition[t], int32_t(number.size()));
    piece[size_t(proper[t])] = it->second;
    for (int j = 0; j < 3; ++j) {
      vertex_piece[size_t(F(proper[t], j))] = it->second;
    }
  }
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const int32_t a = F(f, 0), b = F(f, 1), d = F(f, 2);
    if (a == b || b == d || a == d) {
      piece[size_t(f)] = vertex_piece[size_t(a)];
    }
  }
  count = int32_t(number.size());
  return piece;
}

// a component with more faces than max_faces simplified by vertex clustering (welding within
// a growing tolerance) before HACD, its faces then taking the piece of the simplified face they
// became (or, when they collapsed, of their first vertex)
std::vector<int32_t> split_component(const Component& c, const ConvexDecompositionOptions& o,
                                     int32_t& count) {
  if (c.F.rows() <= o.max_faces) {
    return hacd_partition(c.V, c.F, o.concavity, count);
  }
  // weld until few enough proper faces are left
  const double diag = (c.V.colwise().maxCoeff() - c.V.colwise().minCoeff()).norm();
  double tolerance = diag / 400;
  WeldResult weld;
  std::vector<std::array<int32_t, 3>> kept;
  for (;;) {
    weld = weld_vertices(c.V, tolerance);
    std::set<std::array<int32_t, 3>> seen;
    kept.clear();
    for (Eigen::Index f = 0; f < c.F.rows(); ++f) {
      std::array<int32_t, 3> t = {weld.old_to_new[size_t(c.F(f, 0))],
                                  weld.old_to_new[size_t(c.F(f, 1))],
                                  weld.old_to_new[size_t(c.F(f, 2))]};
      std::array<int32_t, 3> key = t;
      std::sort(key.begin(), key.end());
      if (key[0] != key[1] && key[1] != key[2] && seen.insert(key).second) {
        kept.push_back(t);
      }
    }
    if (int64_t(kept.size()) <= o.max_faces) {
      break;
    }
    tolerance *= 1.5;
  }
  MatX3i F(Eigen::Index(kept.size()), 3);
  std::map<std::array<int32_t, 3>, int32_t> simplified;
  for (size_t k = 0; k < kept.size(); ++k) {
    F.row(Eigen::Index(k)) << kept[k][0], kept[k][1], kept[k][2];
    std::array<int32_t, 3> key = kept[k];
    std::sort(key.begin(), key.end());
    simplified.emplace(key, int32_t(k));
  }
  const std::vector<int32_t> piece = hacd_partition(weld.V, F, o.concavity, count);

  // back to the component's own faces
  std::vector<int32_t> vertex_piece(size_t(weld.V.rows()), 0);
  for (Eigen::Index k = 0; k < F.rows(); ++k) {
    for (int j = 0; j < 3; ++j) {
      vertex_piece[size_t(F(k, j))] = piece[size_t(k)];
    }
  }
  std::vector<int32_t> out(size_t(c.F.rows()));
  for (Eigen::Index f = 0; f < c.F.rows(); ++f) {
    std::array<int32_t, 3> key = {weld.old_to_new[size_t(c.F(f, 0))],
                                  weld.old_to_new[size_t(c.F(f, 1))],
                                  weld.old_to_new[size_t(c.F(f, 2))]};
    std::sort(key.begin(), key.end());
    const auto it = simplified.find(key);
    out[size_t(f)] =
        it != simplified.end() ? piece[size_t(it->second)] : vertex_piece[size_t(key[0])];
  }
  return out;
}

}  // namespace

ConvexDecomposition convex_decomposition(const MatX3d& V, const MatX3i& F,
                                         const FaceComponents& components,
                                         const ConvexDecompositionOptions& options) {
  // the faces of each component
  std::vector<std::vector<int32_t>> faces(size_t(components.count));
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    faces[size_t(components.component[size_t(f)])].push_back(int32_t(f));
  }

  // each component: one piece when convex, else HACD's
  std::vector<std::vector<int32_t>> local_piece(faces.size());
  std::vector<int32_t> local_count(faces.size(), 1);
  parallel_for(size_t(0), faces.size(), [&](size_t k) {
    const Component c = extract(V, F, std::move(faces[k]));
    if (is_convex(c.V, c.F, options.convex_tolerance)) {
      local_piece[k].assign(c.faces.size(), 0);
    } else {
      local_piece[k] = split_component(c, options, local_count[k]);
    }
    faces[k] = c.faces;
  });

  // number the pieces component by component
  ConvexDecomposition out;
  out.face_piece.assign(size_t(F.rows()), 0);
  for (size_t k = 0; k < faces.size(); ++k) {
    for (size_t j = 0; j < faces[k].size(); ++j) {
      out.face_piece[size_t(faces[k][j])] = out.num_pieces + local_piece[k][j];
    }
    out.num_pieces += local_count[k];
  }
  return out;
}

std::vector<MatX3d> piece_points(const MatX3d& V, const MatX3i& F,
                                 const ConvexDecomposition& decomposition) {
  // the distinct vertices of each piece, in ascending order
  std::vector<std::vector<int32_t>> members(size_t(decomposition.num_pieces));
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    for (int j = 0; j < 3; ++j) {
      members[size_t(decomposition.face_piece[size_t(f)])].push_back(F(f, j));
    }
  }
  std::vector<MatX3d> pieces;
  pieces.reserve(members.size());
  for (std::vector<int32_t>& m : members) {
    std::sort(m.begin(), m.end());
    m.erase(std::unique(m.begin(), m.end()), m.end());
    MatX3d P(Eigen::Index(m.size()), 3);
    for (size_t k = 0; k < m.size(); ++k) {
      P.row(Eigen::Index(k)) = V.row(m[k]);
    }
    pieces.push_back(std::move(P));
  }
  return pieces;
}

}  // namespace plinth

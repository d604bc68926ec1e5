// SPDX-License-Identifier: GPL-3.0-or-later
#include "kernels/convex_hull_3d.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <unordered_map>

#include "kernels/union_find.h"

namespace plinth {
namespace {

struct Face {
  int32_t v[3];
  Eigen::Vector3d n;  // unit outward normal
  double d;           // n·x = d on the plane
  bool alive;
};

uint64_t edge_key(int32_t a, int32_t b) { return (uint64_t(uint32_t(a)) << 32) | uint32_t(b); }

}  // namespace

MatX3i convex_hull_3d(const MatX3d& P) {
  const Eigen::Index n = P.rows();
  if (n < 4) {
    return MatX3i(0, 3);
  }
  const double scale = (P.colwise().maxCoeff() - P.colwise().minCoeff()).norm();
  const double eps = 1e-9 * std::max(scale, 1e-300);
  auto p = [&](int32_t i) { return Eigen::Vector3d(P.row(i).transpose()); };

  // a first tetrahedron from extreme points
  int32_t i0 = 0;
  for (int32_t i = 1; i < n; ++i) {
    if (P(i, 0) < P(i0, 0)) {
      i0 = i;
    }
  }
  int32_t i1 = -1, i2 = -1, i3 = -1;
  double best = eps;
  for (int32_t i = 0; i < n; ++i) {
    const double d = (p(i) - p(i0)).norm();
    if (d > best) {
      best = d;
      i1 = i;
    }
  }
  if (i1 < 0) {
    return MatX3i(0, 3);
  }
  best = eps;
  for (int32_t i = 0; i < n; ++i) {
    const double d = (p(i) - p(i0)).cross(p(i1) - p(i0)).norm() / (p(i1) - p(i0)).norm();
    if (d > best) {
      best = d;
      i2 = i;
    }
  }
  if (i2 < 0) {
    return MatX3i(0, 3);
  }
  const Eigen::Vector3d n012 = (p(i1) - p(i0)).cross(p(i2) - p(i0)).normalized();
  best = eps;
  for (int32_t i = 0; i < n; ++i) {
    const double d = std::abs((p(i) - p(i0)).dot(n012));
    if (d > best) {
      best = d;
      i3 = i;
    }
  }
  if (i3 < 0) {
    return MatX3i(0, 3);
  }

  std::vector<Face> faces;
  std::unordered_map<uint64_t, int32_t> edge_face;  // directed edge a->b: the face holding it
  const Eigen::Vector3d inside = 0.25 * (p(i0) + p(i1) + p(i2) + p(i3));
  auto add_face = [&](int32_t a, int32_t b, int32_t c) {
    Eigen::Vector3d nn = (p(b) - p(a)).cross(p(c) - p(a));
    if (nn.dot(p(a) - inside) < 0) {
      std::swap(b, c);
      nn = -nn;
    }
    Face f{{a, b, c}, nn.normalized(), 0.0, true};
    f.d = f.n.dot(p(a));
    const int32_t id = int32_t(faces.size());
    faces.push_back(f);
    for (int k = 0; k < 3; ++k) {
      edge_face[edge_key(f.v[k], f.v[(k + 1) % 3])] = id;
    }
  };
  add_face(i0, i1, i2);
  add_face(i0, i1, i3);
  add_face(i0, i2, i3);
  add_face(i1, i2, i3);

  // insert the other points in a fixed pseudo-random order (no worst case from sorted input):
  // remove the faces a point sees, close the hole from its horizon
  std::vector<int32_t> order;
  order.reserve(size_t(n));
  for (int32_t i = 0; i < n; ++i) {
    if (i != i0 && i != i1 && i != i2 && i != i3) {
      order.push_back(i);
    }
  }
  uint64_t state = 0x9E3779B97F4A7C15ull;
  for (size_t k = order.size(); k > 1; --k) {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    std::swap(order[k - 1], order[size_t((state >> 33) % k)]);
  }
  // each point waits on one face it sees (its conflict); a point no face sees is inside for good
  const auto sees = [&](int32_t f, const Eigen::Vector3d& q) {
    return faces[size_t(f)].alive && faces[size_t(f)].n.dot(q) - faces[size_t(f)].d > eps;
  };
  std::vector<int32_t> conflict(size_t(n), -1);
  std::vector<std::vector<int32_t>> waiting(faces.size());
  for (const int32_t i : order) {
    for (int32_t f = 0; f < 4; ++f) {
      if (sees(f, p(i))) {
        conflict[size_t(i)] = f;
        waiting[size_t(f)].push_back(i);
        break;
      }
    }
  }
  std::vector<int32_t> visible, stack, stamp(faces.size(), -1);
  std::vector<std::pair<int32_t, int32_t>> horizon;
  for (const int32_t i : order) {
    const int32_t start = conflict[size_t(i)];
    conflict[size_t(i)] = -1;
    if (start < 0) {
      continue;
    }
    // the faces q sees: a connected region around its conflict face
    const Eigen::Vector3d q = p(i);
    visible.clear();
    stack.assign(1, start);
    stamp[size_t(start)] = i;
    while (!stack.empty()) {
      const int32_t f = stack.back();
      stack.pop_back();
      if (!sees(f, q)) {
        continue;
      }
      visible.push_back(f);
      for (int k = 0; k < 3; ++k) {
        const auto it =
            edge_face.find(edge_key(faces[size_t(f)].v[(k + 1) % 3], faces[size_t(f)].v[k]));
        if (it != edge_face.end() && stamp[size_t(it->second)] != i) {
          stamp[size_t(it->second)] = i;
          stack.push_back(it->second);
        }
      }
    }
    std::sort(visible.begin(), visible.end());
    for (const int32_t f : visible) {
      faces[size_t(f)].alive = false;
    }
    horizon.clear();
    for (const int32_t f : visible) {
      const Face& face = faces[size_t(f)];
      for (int k = 0; k < 3; ++k) {
        const int32_t a = face.v[k], b = face.v[(k + 1) % 3];
        const auto it = edge_face.find(edge_key(b, a));
        if (it != edge_face.end() && faces[size_t(it->second)].alive) {
          horizon.emplace_back(a, b);
        }
      }
    }
    for (const int32_t f : visible) {
      const Face& face = faces[size_t(f)];
      for (int k = 0; k < 3; ++k) {
        edge_face.erase(edge_key(face.v[k], face.v[(k + 1) % 3]));
      }
    }
    const int32_t first_new = int32_t(faces.size());
    for (const auto& [a, b] : horizon) {
      // keep the removed face's winding: a -> b -> q, outward
      Face f{{a, b, i}, (p(b) - p(a)).cross(q - p(a)).normalized(), 0.0, true};
      f.d = f.n.dot(p(a));
      const int32_t id = int32_t(faces.size());
      faces.push_back(f);
      waiting.emplace_back();
      stamp.push_back(-1);
      for (int k = 0; k < 3; ++k) {
        edge_face[edge_key(f.v[k], f.v[(k + 1) % 3])] = id;
      }
    }
    // the points that waited on a removed face: on a new face they see, else on any live face
    // they see (rare), else inside
    for (const int32_t f : visible) {
      for (const int32_t j : waiting[size_t(f)]) {
        if (conflict[size_t(j)] != f) {
          continue;  // inserted already
        }
        const Eigen::Vector3d r = p(j);
        int32_t to = -1;
        for (int32_t g = first_new; g < int32_t(faces.size()) && to < 0; ++g) {
          to = sees(g, r) ? g : -1;
        }
        for (int32_t g = 0; g < first_new && to < 0; ++g) {
          to = sees(g, r) ? g : -1;
        }
        conflict[size_t(j)] = to;
        if (to >= 0) {
          waiting[size_t(to)].push_back(j);
        }
      }
      std::vector<int32_t>().swap(waiting[size_t(f)]);
    }
  }

  // the live faces
  std::vector<Eigen::Vector3i> out;
  for (const Face& f : faces) {
    if (f.alive) {
      out.emplace_back(f.v[0], f.v[1], f.v[2]);
    }
  }
  MatX3i H(Eigen::Index(out.size()), 3);
  for (size_t k = 0; k < out.size(); ++k) {
    H.row(Eigen::Index(k)) = out[k].transpose();
  }
  return H;
}

std::vector<HullFacet> hull_facets(const MatX3d& P, const MatX3i& hull, double max_angle) {
  const int32_t nt = int32_t(hull.rows());
  std::vector<Eigen::Vector3d> normal(static_cast<size_t>(nt));
  std::vector<double> area(static_cast<size_t>(nt));
  std::unordered_map<uint64_t, int32_t> edge_triangle;
  for (int32_t t = 0; t < nt; ++t) {
    const Eigen::Vector3d a = P.row(hull(t, 0)), b = P.row(hull(t, 1)), c = P.row(hull(t, 2));
    const Eigen::Vector3d cr = (b - a).cross(c - a);
    area[size_t(t)] = 0.5 * cr.norm();
    normal[size_t(t)] = cr.normalized();
    for (int k = 0; k < 3; ++k) {
      edge_triangle[edge_key(hull(t, k), hull(t, (k + 1) % 3))] = t;
    }
  }
  // neighbours across edges with agreeing normals join
  DisjointSets sets(static_cast<size_t>(nt));
  const double cos_max = std::cos(max_angle);
  for (int32_t t = 0; t < nt; ++t) {
    for (int k = 0; k < 3; ++k) {
      const auto it = edge_triangle.find(edge_key(hull(t, (k + 1) % 3), hull(t, k)));
      if (it != edge_triangle.end() &&
          normal[size_t(t)].dot(normal[size_t(it->second)]) > cos_max) {
        sets.unite(t, it->second);
      }
    }
  }
  // the facets, numbered by their lowest triangle
  std::unordered_map<int32_t, size_t> facet_of_root;
  std::vector<HullFacet> facets;
  for (int32_t t = 0; t < nt; ++t) {
    const int32_t root = sets.find(t);
    const auto [it, fresh] = facet_of_root.try_emplace(root, facets.size());
    if (fresh) {
      facets.emplace_back();
      facets.back().n = Eigen::Vector3d::Zero();
    }
    HullFacet& f = facets[it->second];
    const Eigen::Vector3d c =
        (P.row(hull(t, 0)) + P.row(hull(t, 1)) + P.row(hull(t, 2))).transpose() / 3.0;
    f.triangles.push_back(t);
    f.n += area[size_t(t)] * normal[size_t(t)];
    f.centroid += area[size_t(t)] * c;
    f.area += area[size_t(t)];
    for (int k = 0; k < 3; ++k) {
      f.vertices.push_back(hull(t, k));
    }
  }
  for (HullFacet& f : facets) {
    f.n.normalize();
    f.centroid /= std::max(f.area, 1e-300);
    std::sort(f.vertices.begin(), f.vertices.end());
    f.vertices.erase(std::unique(f.vertices.begin(), f.vertices.end()), f.vertices.end());
  }
  return facets;
}

}  // namespace plinth

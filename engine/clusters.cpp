// SPDX-License-Identifier: GPL-3.0-or-later
#include "engine/clusters.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <map>
#include <numeric>
#include <unordered_map>

#include "kernels/convex_hull_2d.h"
#include "kernels/face_adjacency.h"
#include "kernels/plane_fit.h"
#include "kernels/union_find.h"

namespace plinth {
namespace {

Eigen::Vector3d face_centroid(const Mesh& m, int32_t f) {
  return (m.V.row(m.F(f, 0)) + m.V.row(m.F(f, 1)) + m.V.row(m.F(f, 2))).transpose() / 3.0;
}

// +1 convex, -1 concave, 0 undecided, for the lines p_f + t n_i and p_g + s n_j
int edge_convexity(const Eigen::Vector3d& p_f, const Eigen::Vector3d& n_i,
                   const Eigen::Vector3d& p_g, const Eigen::Vector3d& n_j) {
  // least squares t n_i - s n_j = p_g - p_f, in the plane of the two normals
  const Eigen::Vector3d d = p_g - p_f;
  const double c = n_i.dot(n_j);
  const double det = 1.0 - c * c;
  if (det <= 1e-12) {
    return 0;
  }
  const double t = (n_i.dot(d) - c * n_j.dot(d)) / det;
  const double s = (c * n_i.dot(d) - n_j.dot(d)) / det;
  if (t < 0 && s < 0) {
    return 1;
  }
  if (t > 0 && s > 0) {
    return -1;
  }
  return 0;
}

// boundary loops of one cluster: signed areas about its normal (outer loops positive). A loop
// follows the cluster's border sides (sides of its faces whose edge has no other face of the
// cluster) head to tail. Where the border passes a vertex more than once (a pinch: a hole
// touching the rim, or another hole, at a corner), more than one border side leaves it: the
// loop goes on along the one first met turning counterclockwise about the normal from the side
// it came along, through the gap outside the cluster, so that each loop bounds one gap (one
// hole, or the outside) and the loops do not depend on how the vertices are numbered
std::vector<double> boundary_loop_areas(const Mesh& mesh, const FaceAdjacency& adj,
                                        const std::vector<int32_t>& face_cluster,
                                        const std::vector<int32_t>& faces,
                                        const Eigen::Vector3d& n) {
  // the border sides, as (head, tail) vertices, in face order
  const int32_t id = face_cluster[size_t(faces[0])];
  std::vector<std::array<int32_t, 2>> border;
  for (int32_t f : faces) {
    for (int k = 0; k < 3; ++k) {
      const int32_t e = adj.face_edges[size_t(3 * f + k)];
      bool inner = false;
      for (int64_t q = adj.edge_face_offsets[size_t(e)]; q < adj.edge_face_offsets[size_t(e) + 1];
           ++q) {
        const int32_t g = adj.edge_faces[size_t(q)];
        inner = inner || (g != f && face_cluster[size_t(g)] == id);
      }
      if (!inner) {
        border.push_back({mesh.F(f, k), mesh.F(f, (k + 1) % 3)});
      }
    }
  }
  // their numbers by head vertex (those leaving a vertex together, in face order)
  std::vector<int32_t> by_head(border.size());
  std::iota(by_head.begin(), by_head.end(), 0);
  std::sort(by_head.begin(), by_head.end(), [&](int32_t a, int32_t b) {
    return border[size_t(a)][0] != border[size_t(b)][0]
               ? border[size_t(a)][0] < border[size_t(b)][0]
               : a < b;
  });
  // the border sides leaving vertex v, as a range of by_head
  const auto leaving = [&](int32_t v) {
    const auto first = std::partition_point(by_head.begin(), by_head.end(),
                                            [&](int32_t b) { return border[size_t(b)][0] < v; });
    auto last = first;
    while (last != by_head.end() && border[size_t(*last)][0] == v) {
      ++last;
    }
    return std::pair{first, last};
  };
  std::vector<uint8_t> used(border.size(), 0);
  const auto position = [&](int32_t v) -> Eigen::Vector3d { return mesh.V.row(v).transpose(); };

  // the border side after border side b on the loop from border side `start`: of the sides
  // left leaving b's tail (and `start`, if it leaves there), the first turning counterclockwise
  // from b reversed; -1 where that is `start` (the loop closes) or there is none (an open chain
  // of non-manifold junk, closed where it ends)
  const auto next = [&](int32_t b, int32_t start) -> int32_t {
    const int32_t v = border[size_t(b)][1];
    const Eigen::Vector3d back = position(border[size_t(b)][0]) - position(v);
    int32_t best = -1;
    double best_turn = 0;
    const auto consider = [&](int32_t c) {
      const Eigen::Vector3d out = position(border[size_t(c)][1]) - position(v);
      // (the counterclockwise angle from back to out, in (0, 2 pi])
      double turn = std::atan2(n.dot(back.cross(out)), back.dot(out));
      if (turn <= 0) {
        turn += 2 * M_PI;
      }
      if (best < 0 || turn < best_turn) {
        best = c;
        best_turn = turn;
      }
    };
    // (the sides to choose from; by their angles only where there are several)
    const auto [first, last] = leaving(v);
    const bool at_start = border[size_t(start)][0] == v;
    const auto left = std::count_if(first, last, [&](int32_t c) { return !used[size_t(c)]; }) +
                      (at_start ? 1 : 0);
    for (auto it = first; it != last; ++it) {
      const int32_t c = *it;
      if (!used[size_t(c)]) {
        if (left == 1) {
          return c;
        }
        consider(c);
      }
    }
    if (at_start && left > 1) {
      consider(start);
    }
    return best == start ? -1 : best;
  };

  // chain them into loops and measure each: twice the signed area is the sum of the sides'
  // cross products about the loop's first vertex
  std::vector<double> areas;
  for (int32_t start = 0; start < int32_t(border.size()); ++start) {
    if (used[size_t(start)]) {
      continue;
    }
    const Eigen::Vector3d p0 = position(border[size_t(start)][0]);
    Eigen::Vector3d twice = Eigen::Vector3d::Zero();
    for (int32_t b = start; b >= 0; b = next(b, start)) {
      used[size_t(b)] = 1;
      twice += (position(border[size_t(b)][0]) - p0).cross(position(border[size_t(b)][1]) - p0);
    }
    areas.push_back(0.5 * twice.dot(n));
  }
  return areas;
}

struct PairStats {
  double length = 0;
  double convex = 0;
  double concave = 0;
};

}  // namespace

const char* convexity_name(Convexity c) {
  switch (c) {
    case Convexity::kConvex:
      return "CONVEX";
    case Convexity::kConcave:
      return "CONCAVE";
    case Convexity::kNotClassified:
      return "NOTCLASSIFIED";
  }
  return "NOTCLASSIFIED";
}

ClusteredModel cluster_model(const Mesh& mesh, const ClusterOptions& options,
                             const std::filesystem::path& cache_dir) {
  const auto start = std::chrono::steady_clock::now();
  ClusteredModel out;
  FaceAdjacency adj;
  const PlanarClusters pc = cached_planar_clusters(mesh, options.planar, cache_dir, out.cache, adj);
  out.planar_clusters = pc.num_clusters;

  // members and fitted plane of each planar cluster
  std::vector<Cluster> planar(size_t(pc.num_clusters));
  for (int32_t f = 0; f < mesh.F.rows(); ++f) {
    planar[size_t(pc.face_cluster[size_t(f)])].faces.push_back(f);
  }
  for (int32_t c = 0; c < pc.num_clusters; ++c) {
    Cluster& k = planar[size_t(c)];
    k.id = c;
    const PlaneFit plane = fit_plane(mesh.V, mesh.F, k.faces);
    k.area = plane.area;
    k.n_M = plane.normal;
    k.p_MC = plane.centroid;
  }

  // shared boundary lengths and per-edge convexity between neighbouring clusters
  std::map<std::pair<int32_t, int32_t>, PairStats> pairs;  // (i, j) both ways
  for (size_t e = 0; e < adj.num_edges(); ++e) {
    const auto [u, v] = adj.edge_vertices[e];
    const double length = (mesh.V.row(u) - mesh.V.row(v)).norm();
    const int64_t lo = adj.edge_face_offsets[e], hi = adj.edge_face_offsets[e + 1];
    for (int64_t q = lo; q < hi; ++q) {
      for (int64_t r = lo; r < hi; ++r) {
        const int32_t f = adj.edge_faces[size_t(q)], g = adj.edge_faces[size_t(r)];
        const int32_t i = pc.face_cluster[size_t(f)], j = pc.face_cluster[size_t(g)];
        if (i == j) {
          continue;
        }
        PairStats& s = pairs[{i, j}];
        s.length += length;
        const Cluster& ci = planar[size_t(i)];
        const Cluster& cj = planar[size_t(j)];
        const int sign =
            edge_convexity(face_centroid(mesh, f), ci.n_M, face_centroid(mesh, g), cj.n_M);
        if (sign > 0) {
          s.convex += length;
        } else if (sign < 0) {
          s.concave += length;
        }
      }
    }
  }

  // neighbours, and convexity from the neighbours that are not flat
  const double cos_flat = std::cos(options.flat_angle);
  std::vector<int> n_convex(planar.size(), 0), n_concave(planar.size(), 0);
  for (const auto& [key, s] : pairs) {
    Cluster& ci = planar[size_t(key.first)];
    ci.neighbors.push_back({key.second, s.length});
    if (ci.n_M.dot(planar[size_t(key.second)].n_M) > cos_flat) {
      continue;
    }
    if (s.convex > s.concave) {
      ++n_convex[size_t(key.first)];
    } else if (s.concave > s.convex) {
      ++n_concave[size_t(key.first)];
    } else {
      ++n_convex[size_t(key.first)];
      ++n_concave[size_t(key.first)];
    }
  }
  for (size_t c = 0; c < planar.size(); ++c) {
    Cluster& k = planar[c];
    k.convexity = n_convex[c] > 0 && n_concave[c] == 0   ? Convexity::kConvex
                  : n_concave[c] > 0 && n_convex[c] == 0 ? Convexity::kConcave
                                                         : Convexity::kNotClassified;
    // holes: boundary loops running against the normal
    const std::vector<double> loops =
        boundary_loop_areas(mesh, adj, pc.face_cluster, k.faces, k.n_M);
    k.holes = int32_t(std::count_if(loops.begin(), loops.end(), [](double a) { return a < 0; }));
  }

  // table legs: CONVEX non-neighbours on a common plane, found through buckets of quantised
  // normals (cell 0.25) and plane offsets (cell wide enough that no qualifying pair is missed)
  DisjointSets groups(planar.size());
  auto find = [&](int32_t x) { return groups.find(x); };
  {
    const Eigen::Vector3d centre =
        0.5 * (mesh.V.colwise().minCoeff() + mesh.V.colwise().maxCoeff()).transpose();
    const double radius = 0.5 * (mesh.V.colwise().maxCoeff() - mesh.V.colwise().minCoeff()).norm();
    // |d_i - d_j| <= |(p_i - p_j)·n_i| + |n_i - n_j| |p_j - centre| with |n_i - n_j|² = 2 m_ij
    const double offset_cell =
        options.leg_offset + std::sqrt(2.0 * options.leg_normal) * radius + 1e-12;
    const double normal_cell = 0.25;
    std::unordered_map<uint64_t, std::vector<int32_t>> buckets;
    auto key = [](int64_t x, int64_t y, int64_t z, int64_t d) {
      return (uint64_t(x & 0xff) << 24) | (uint64_t(y & 0xff) << 16) | (uint64_t(z & 0xff) << 8) |
             uint64_t(d & 0xff);
    };
    auto cell = [&](const Cluster& k, int64_t c[4]) {
      for (int a = 0; a < 3; ++a) {
        c[a] = int64_t(std::floor(k.n_M[a] / normal_cell));
      }
      c[3] = int64_t(std::floor(k.n_M.dot(k.p_MC - centre) / offset_cell));
    };
    std::vector<int32_t> convex;
    for (const Cluster& k : planar) {
      if (k.convexity == Convexity::kConvex) {
        int64_t c[4];
        cell(k, c);
        buckets[key(c[0], c[1], c[2], c[3])].push_back(k.id);
        convex.push_back(k.id);
      }
    }
    // |n_i - n_j| <= sqrt(2 * 0.05) < 0.32: neighbouring normal cells hold every candidate
    const int reach = int(std::ceil(std::sqrt(2.0 * options.leg_normal) / normal_cell));
    for (int32_t i : convex) {
      const Cluster& ci = planar[size_t(i)];
      int64_t c[4];
      cell(ci, c);
      for (int64_t dx = -reach; dx <= reach; ++dx) {
        for (int64_t dy = -reach; dy <= reach; ++dy) {
          for (int64_t dz = -reach; dz <= reach; ++dz) {
            for (int64_t dd = -1; dd <= 1; ++dd) {
              auto it = buckets.find(key(c[0] + dx, c[1] + dy, c[2] + dz, c[3] + dd));
              if (it == buckets.end()) {
                continue;
              }
              for (int32_t j : it->second) {
                const Cluster& cj = planar[size_t(j)];
                if (j <= i || 1.0 - ci.n_M.dot(cj.n_M) >= options.leg_normal ||
                    std::abs((ci.p_MC - cj.p_MC).dot(ci.n_M)) >= options.leg_offset ||
                    std::abs((cj.p_MC - ci.p_MC).dot(cj.n_M)) >= options.leg_offset) {
                  continue;
                }
                const bool neighbours =
                    std::any_of(ci.neighbors.begin(), ci.neighbors.end(),
                                [&](const ClusterNeighbor& n) { return n.cluster == j; });
                if (!neighbours) {
                  groups.unite(i, j);
                }
              }
            }
          }
        }
      }
    }
  }

  // the final clusters: each group of planar clusters becomes one, numbered by lowest face
  std::vector<int32_t> final_id(planar.size(), -1);
  for (const Cluster& k : planar) {  // planar ids are already ordered by lowest face
    const int32_t g = find(k.id);
    if (final_id[size_t(g)] < 0) {
      final_id[size_t(g)] = int32_t(out.clusters.size());
      out.clusters.emplace_back();
      out.clusters.back().id = final_id[size_t(g)];
      out.clusters.back().parts = 0;
    }
    Cluster& m = out.clusters[size_t(final_id[size_t(g)])];
    m.faces.insert(m.faces.end(), k.faces.begin(), k.faces.end());
    m.parts += 1;
    m.holes += k.holes;
    m.convexity = k.convexity;
    m.n_M = m.parts == 1 ? k.n_M : Eigen::Vector3d(m.n_M * m.area + k.n_M * k.area);
    m.p_MC = m.parts == 1 ? k.p_MC : Eigen::Vector3d(m.p_MC * m.area + k.p_MC * k.area);
    m.area += k.area;
    if (m.parts > 1) {
      m.n_M.normalize();
      m.p_MC /= m.area;
    }
  }
  for (const Cluster& k : planar) {
    final_id[size_t(k.id)] = final_id[size_t(find(k.id))];
  }
  // in-plane frame, hull and bounding rectangle; contact candidates by area
  double largest = 0;
  for (Cluster& m : out.clusters) {
    std::sort(m.faces.begin(), m.faces.end());
    m.table_leg = m.parts > 1;
    m.u_M = m.n_M.unitOrthogonal();
    m.w_M = m.n_M.cross(m.u_M);
    std::vector<Eigen::Vector2d> projected;
    projected.reserve(3 * m.faces.size());
    for (int32_t f : m.faces) {
      for (int k = 0; k < 3; ++k) {
        const Eigen::Vector3d p = mesh.V.row(mesh.F(f, k)).transpose() - m.p_MC;
        projected.emplace_back(p.dot(m.u_M), p.dot(m.w_M));
      }
    }
    m.hull = convex_hull_2d(std::move(projected));
    m.rectangle = min_area_rectangle(m.hull);
    largest = std::max(largest, m.area);
  }
  for (Cluster& m : out.clusters) {
    m.contact = m.area >= options.min_contact_ratio * largest;
  }

  // neighbours of the final clusters, shared lengths summed
  std::map<std::pair<int32_t, int32_t>, double> shared;
  for (const auto& [key, s] : pairs) {
    const int32_t i = final_id[size_t(key.first)], j = final_id[size_t(key.second)];
    if (i != j) {
      shared[{i, j}] += s.length;
    }
  }
  for (const auto& [key, length] : shared) {
    out.clusters[size_t(key.first)].neighbors.push_back({key.second, length});
  }
  out.face_cluster.resize(size_t(mesh.F.rows()));
  for (int32_t f = 0; f < mesh.F.rows(); ++f) {
    out.face_cluster[size_t(f)] = final_id[size_t(pc.face_cluster[size_t(f)])];
  }
  out.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace plinth

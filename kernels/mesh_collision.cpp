// SPDX-License-Identifier: GPL-3.0-or-later
#include "kernels/mesh_collision.h"

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/math/bv/OBBRSS.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>

#include <algorithm>
#include <limits>
#include <numeric>
#include <vector>

#include "kernels/ray_scene.h"
#include "kernels/union_find.h"

namespace plinth {

using Bvh = fcl::BVHModel<fcl::OBBRSSd>;

// the distance queries' tolerance: 2% or 0.5 mm of error lets the traversal prune far pairs
// (exact distances cost 20x more)
constexpr double kDistanceRelErr = 0.02, kDistanceAbsErr = 5e-4;

struct CollisionMesh::Impl {
  std::shared_ptr<Bvh> bvh;
  int64_t triangles = 0;
  // the connected pieces of the surface (triangles joined at shared vertices), each by a ball
  // holding it and one of its vertices
  struct Piece {
    Eigen::Vector3d center;
    double radius;
    Eigen::Vector3d vertex;
  };
  std::vector<Piece> pieces;
  // a convex hull's: the planes of its faces of non-zero area, n·x <= d inside (else empty)
  std::vector<Eigen::Vector4d> planes;
};

namespace {

// the tree of the listed faces, with the vertices they use
std::unique_ptr<CollisionMesh::Impl> build(const MatX3d& V, const MatX3i& F,
                                           std::span<const int32_t> faces) {
  auto impl = std::make_unique<CollisionMesh::Impl>();
  impl->bvh = std::make_shared<Bvh>();
  impl->triangles = int64_t(faces.size());
  if (faces.empty()) {
    return impl;
  }
  std::vector<fcl::Vector3d> points;
  points.reserve(size_t(V.rows()));
  for (Eigen::Index v = 0; v < V.rows(); ++v) {
    points.emplace_back(V(v, 0), V(v, 1), V(v, 2));
  }
  std::vector<fcl::Triangle> triangles;
  triangles.reserve(faces.size());
  for (const int32_t f : faces) {
    triangles.emplace_back(size_t(F(f, 0)), size_t(F(f, 1)), size_t(F(f, 2)));
  }
  impl->bvh->beginModel(int(triangles.size()), int(points.size()));
  impl->bvh->addSubModel(points, triangles);
  impl->bvh->endModel();
  impl->bvh->computeLocalAABB();

  // the pieces: vertices joined through their triangles, then each piece's box, whose centre
  // and half diagonal make its ball
  DisjointSets sets(size_t(V.rows()));
  for (const int32_t f : faces) {
    sets.unite(F(f, 0), F(f, 1));
    sets.unite(F(f, 0), F(f, 2));
  }
  std::vector<int32_t> piece_of(size_t(V.rows()), -1);
  std::vector<Eigen::AlignedBox3d> boxes;
  for (const int32_t f : faces) {
    for (int k = 0; k < 3; ++k) {
      const int32_t r = sets.find(F(f, k));
      if (piece_of[size_t(r)] < 0) {
        piece_of[size_t(r)] = int32_t(boxes.size());
        boxes.emplace_back();
        impl->pieces.push_back({Eigen::Vector3d::Zero(), 0, V.row(F(f, k)).transpose()});
      }
      boxes[size_t(piece_of[size_t(r)])].extend(V.row(F(f, k)).transpose());
    }
  }
  for (size_t i = 0; i < boxes.size(); ++i) {
    impl->pieces[i].center = boxes[i].center();
    impl->pieces[i].radius = 0.5 * boxes[i].diagonal().norm();
  }
  return impl;
}

}  // namespace

CollisionMesh::CollisionMesh(const MatX3d& V, const MatX3i& F) {
  std::vector<int32_t> all(size_t(F.rows()));
  std::iota(all.begin(), all.end(), 0);
  impl_ = build(V, F, all);
}

CollisionMesh::CollisionMesh(const MatX3d& V, const MatX3i& F, std::span<const int32_t> faces)
    : impl_(build(V, F, faces)) {}

CollisionMesh::CollisionMesh(const MatX3d& V, const MatX3i& H, ConvexHull) : CollisionMesh(V, H) {
  // the face planes; a sliver's normal is unreliable and leaving a plane out only lets more
  // points count as inside, the safe side
  for (Eigen::Index t = 0; t < H.rows(); ++t) {
    const Eigen::Vector3d a = V.row(H(t, 0)), b = V.row(H(t, 1)), c = V.row(H(t, 2));
    const Eigen::Vector3d n = (b - a).cross(c - a);
    const double scale = std::max({(b - a).squaredNorm(), (c - a).squaredNorm(), 1e-300});
    if (n.norm() > 1e-9 * scale) {
      const Eigen::Vector3d u = n.normalized();
      impl_->planes.emplace_back(u.x(), u.y(), u.z(), u.dot(a));
    }
  }
}

CollisionMesh::~CollisionMesh() = default;

int64_t CollisionMesh::triangles() const { return impl_->triangles; }

bool meshes_collide(const CollisionMesh& a, const Eigen::Isometry3d& X_WA, const CollisionMesh& b,
                    const Eigen::Isometry3d& X_WB) {
  if (a.impl_->triangles == 0 || b.impl_->triangles == 0) {
    return false;
  }
  // the geometry overloads: a CollisionObject would recompute (and write) the shared tree's
  // bounding box over all its vertices on every construction
  fcl::CollisionRequestd request(1, false);
  fcl::CollisionResultd result;
  fcl::collide(a.impl_->bvh.get(), fcl::Transform3d(X_WA.matrix()), b.impl_->bvh.get(),
               fcl::Transform3d(X_WB.matrix()), request, result);
  return result.isCollision();
}

namespace {

// whether some piece of b lies inside the convex hull `hull` (a tree with planes), given that
// their surfaces are apart: each piece is then wholly inside or outside, so one vertex of each
// piece near the hull tells (a plane left out for a sliver only lets more count as inside)
bool piece_inside_hull(const CollisionMesh::Impl& hull, const Eigen::Isometry3d& X_WA,
                       const CollisionMesh::Impl& b, const Eigen::Isometry3d& X_WB) {
  const std::vector<Eigen::Vector4d>& planes = hull.planes;
  const CollisionMesh::Impl::Piece& ball = hull.pieces.front();
  const Eigen::Isometry3d X_AB = X_WA.inverse() * X_WB;
  for (const CollisionMesh::Impl::Piece& piece : b.pieces) {
    if ((X_AB * piece.center - ball.center).norm() > piece.radius + ball.radius) {
      continue;
    }
    const Eigen::Vector3d p_A = X_AB * piece.vertex;
    if (std::all_of(planes.begin(), planes.end(), [&](const Eigen::Vector4d& plane) {
          return plane.head<3>().dot(p_A) <= plane.w();
        })) {
      return true;
    }
  }
  return false;
}

}  // namespace

bool meshes_collide_via_hull(const CollisionMesh& a, const CollisionMesh& a_hull,
                             const Eigen::Isometry3d& X_WA, const CollisionMesh& b,
                             const Eigen::Isometry3d& X_WB) {
  if (a.impl_->triangles == 0 || b.impl_->triangles == 0) {
    return false;
  }
  // apart from the hull's surface and outside its solid, b is apart from a, which lies within
  // (asked when the hull is the smaller tree by 4x: else the hull's test costs about as much as
  // a's, and a second test follows whenever the hull meets b)
  if (a_hull.impl_->triangles > 0 && 4 * a_hull.impl_->triangles <= a.impl_->triangles &&
      !a_hull.impl_->planes.empty() && !meshes_collide(a_hull, X_WA, b, X_WB) &&
      !piece_inside_hull(*a_hull.impl_, X_WA, *b.impl_, X_WB)) {
    return false;
  }
  return meshes_collide(a, X_WA, b, X_WB);
}

namespace {

// the distance of two non-empty trees within the tolerance, the traversal pruning against
// `upper` (an actual distance between the surfaces, or the largest double) from its start
double tree_distance(const Bvh& a, const fcl::Transform3d& tf_a, const Bvh& b,
                     const fcl::Transform3d& tf_b, double upper) {
  fcl::DistanceRequestd request;
  request.rel_err = kDistanceRelErr;
  request.abs_err = kDistanceAbsErr;
  fcl::DistanceResultd result(upper);
  fcl::distance(&a, tf_a, &b, tf_b, request, result);
  return std::max(0.0, result.min_distance);
}

}  // namespace

double mesh_distance(const CollisionMesh& a, const Eigen::Isometry3d& X_WA, const CollisionMesh& b,
                     const Eigen::Isometry3d& X_WB) {
  if (a.impl_->triangles == 0 || b.impl_->triangles == 0) {
    return std::numeric_limits<double>::infinity();
  }
  return tree_distance(*a.impl_->bvh, fcl::Transform3d(X_WA.matrix()), *b.impl_->bvh,
                       fcl::Transform3d(X_WB.matrix()), std::numeric_limits<double>::max());
}

double mesh_distance_via_hull(const CollisionMesh& a, const CollisionMesh& a_hull,
                              const Eigen::Isometry3d& X_WA, const CollisionMesh& b,
                              const Eigen::Isometry3d& X_WB) {
  if (a.impl_->triangles == 0 || b.impl_->triangles == 0) {
    return std::numeric_limits<double>::infinity();
  }
  const fcl::Transform3d tf_a(X_WA.matrix()), tf_b(X_WB.matrix());

  // the hull's distance to b (a tight tolerance: it may be the lower bound), and an upper
  // bound from it: its nearest triangle's corners (vertices of a) to b's nearest triangle
  // (FCL's primitive ids are the trees' triangle indices)
  double upper = std::numeric_limits<double>::max();
  double lower = 0;
  if (a_hull.impl_->triangles > 0) {
    constexpr double kHullRelErr = 0.002, kHullAbsErr = 5e-5;
    fcl::DistanceRequestd request;
    request.rel_err = kHullRelErr;
    request.abs_err = kHullAbsErr;
    fcl::DistanceResultd result;
    fcl::distance(a_hull.impl_->bvh.get(), tf_a, b.impl_->bvh.get(), tf_b, request, result);
    const Bvh& hull = *a_hull.impl_->bvh;
    const Bvh& on_a = *a.impl_->bvh;
    const Bvh& on_b = *b.impl_->bvh;
    if (result.b1 >= 0 && result.b1 < hull.num_tris && result.b2 >= 0 &&
        result.b2 < on_b.num_tris) {
      const fcl::Triangle& t_b = on_b.tri_indices[result.b2];
      const Eigen::Vector3d q0 = X_WB * on_b.vertices[t_b[0]];
      const Eigen::Vector3d q1 = X_WB * on_b.vertices[t_b[1]];
      const Eigen::Vector3d q2 = X_WB * on_b.vertices[t_b[2]];
      for (int k = 0; k < 3; ++k) {
        const size_t v = hull.tri_indices[result.b1][k];
        if (v < size_t(on_a.num_vertices)) {
          const Eigen::Vector3d p = X_WA * on_a.vertices[v];
          upper = std::min(upper, (closest_point_on_triangle(p, q0, q1, q2) - p).norm());
        }
      }
    }
    // what FCL's pruning guarantees of the hull's true distance
    const double r = result.min_distance;
    lower = std::max(0.0, std::max(r - kHullAbsErr, r / (1 + kHullRelErr)));
  }

  // the hull's distance bounds a's from below when no piece of b lies inside the hull
  if (lower > 0 && !a_hull.impl_->planes.empty() &&
      upper - lower <= std::min(kDistanceAbsErr, kDistanceRelErr * lower) &&
      !piece_inside_hull(*a_hull.impl_, X_WA, *b.impl_, X_WB)) {
    return upper;
  }

  // the full query, pruning against the upper bound from the start
  return tree_distance(*a.impl_->bvh, tf_a, *b.impl_->bvh, tf_b, upper);
}

}  // namespace plinth

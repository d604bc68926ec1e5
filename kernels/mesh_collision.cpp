// SPDX-License-Identifier: GPL-3.0-or-later
#include "kernels/mesh_collision.h"

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/math/bv/OBBRSS.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>

#include <limits>
#include <numeric>
#include <vector>

namespace plinth {

using Bvh = fcl::BVHModel<fcl::OBBRSSd>;

struct CollisionMesh::Impl {
  std::shared_ptr<Bvh> bvh;
  int64_t triangles = 0;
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

double mesh_distance(const CollisionMesh& a, const Eigen::Isometry3d& X_WA, const CollisionMesh& b,
                     const Eigen::Isometry3d& X_WB) {
  if (a.impl_->triangles == 0 || b.impl_->triangles == 0) {
    return std::numeric_limits<double>::infinity();
  }
  // 2% or 0.5 mm of error lets the traversal prune far pairs (exact distances cost 20x more)
  fcl::DistanceRequestd request;
  request.rel_err = 0.02;
  request.abs_err = 5e-4;
  fcl::DistanceResultd result;
  fcl::distance(a.impl_->bvh.get(), fcl::Transform3d(X_WA.matrix()), b.impl_->bvh.get(),
                fcl::Transform3d(X_WB.matrix()), request, result);
  return std::max(0.0, result.min_distance);
}

}  // namespace plinth

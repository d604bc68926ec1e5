// SPDX-License-Identifier: GPL-3.0-or-later
#include "kernels/rigid_drop.h"

#include <btBulletDynamicsCommon.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>

namespace plinth {
namespace {

// a convex hull shape of a point set (shifted by -offset), with polyhedral contact clipping
std::unique_ptr<btConvexHullShape> hull_shape(const MatX3d& points, const Eigen::Vector3d& offset,
                                              double margin) {
  auto shape = std::make_unique<btConvexHullShape>();
  for (Eigen::Index k = 0; k < points.rows(); ++k) {
    const Eigen::Vector3d p = points.row(k).transpose() - offset;
    shape->addPoint(btVector3(p.x(), p.y(), p.z()), false);
  }
  shape->recalcLocalAabb();
  shape->setMargin(btScalar(margin));
  shape->initializePolyhedralFeatures();
  return shape;
}

btTransform to_bullet(const Eigen::Isometry3d& X) {
  const Eigen::Matrix3d R = X.linear();
  btMatrix3x3 basis(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0), R(2, 1),
                    R(2, 2));
  const Eigen::Vector3d t = X.translation();
  return btTransform(basis, btVector3(t.x(), t.y(), t.z()));
}

Eigen::Isometry3d from_bullet(const btTransform& T) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  const btMatrix3x3& B = T.getBasis();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) {
      X.linear()(r, c) = B[r][c];
    }
  }
  X.translation() = Eigen::Vector3d(T.getOrigin().x(), T.getOrigin().y(), T.getOrigin().z());
  return X;
}

}  // namespace

DropResult rigid_drop(const std::vector<MatX3d>& object_pieces, const Eigen::Vector3d& p_OG,
                      const std::vector<MatX3d>& env_pieces, const Eigen::Isometry3d& X_WO,
                      const DropOptions& options) {
  if (object_pieces.empty()) {
    throw std::invalid_argument("rigid_drop: the object has no convex piece");
  }
  // the world
  btDefaultCollisionConfiguration configuration;
  btCollisionDispatcher dispatcher(&configuration);
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  btDiscreteDynamicsWorld world(&dispatcher, &broadphase, &solver, &configuration);
  world.setGravity(btVector3(options.gravity_W.x(), options.gravity_W.y(), options.gravity_W.z()));

  // the environment: static hulls
  std::vector<std::unique_ptr<btConvexHullShape>> shapes;
  std::vector<std::unique_ptr<btRigidBody>> bodies;
  for (const MatX3d& piece : env_pieces) {
    shapes.push_back(hull_shape(piece, Eigen::Vector3d::Zero(), options.margin));
    btRigidBody::btRigidBodyConstructionInfo info(0.0, nullptr, shapes.back().get());
    info.m_friction = btScalar(options.friction);
    bodies.push_back(std::make_unique<btRigidBody>(info));
    world.addRigidBody(bodies.back().get());
  }

  // the object: a compound of hulls about its centre of mass, 1 kg (the outcome does not depend
  // on the mass), starting at rest at X_WO
  btCompoundShape compound;
  for (const MatX3d& piece : object_pieces) {
    shapes.push_back(hull_shape(piece, p_OG, options.margin));
    compound.addChildShape(btTransform::getIdentity(), shapes.back().get());
  }
  btVector3 inertia(0, 0, 0);
  compound.calculateLocalInertia(1.0, inertia);
  Eigen::Isometry3d X_WG = X_WO;
  X_WG.translation() = X_WO * p_OG;
  btDefaultMotionState motion(to_bullet(X_WG));
  btRigidBody::btRigidBodyConstructionInfo info(1.0, &motion, &compound, inertia);
  info.m_friction = btScalar(options.friction);
  btRigidBody object(info);
  object.setActivationState(DISABLE_DEACTIVATION);
  world.addRigidBody(&object);

  // how deep the object starts in the environment's pieces
  world.performDiscreteCollisionDetection();
  double penetration = 0;
  for (int m = 0; m < dispatcher.getNumManifolds(); ++m) {
    const btPersistentManifold* manifold = dispatcher.getManifoldByIndexInternal(m);
    for (int c = 0; c < manifold->getNumContacts(); ++c) {
      penetration = std::max(penetration, -double(manifold->getContactPoint(c).getDistance()));
    }
  }

  // fixed steps
  const int steps = int(std::lround(options.seconds / options.time_step));
  for (int k = 0; k < steps; ++k) {
    world.stepSimulation(btScalar(options.time_step), 1, btScalar(options.time_step));
  }

  // where it went
  const Eigen::Isometry3d X_WG_end = from_bullet(object.getWorldTransform());
  DropResult r;
  r.initial_penetration = penetration;
  r.X_WO = X_WG_end;
  r.X_WO.translation() = X_WG_end.translation() - X_WG_end.linear() * p_OG;
  r.moved = (X_WG_end.translation() - X_WG.translation()).norm();
  r.turned = Eigen::AngleAxisd(X_WG_end.linear() * X_WG.linear().transpose()).angle();

  world.removeRigidBody(&object);
  for (auto& b : bodies) {
    world.removeRigidBody(b.get());
  }
  return r;
}

}  // namespace plinth

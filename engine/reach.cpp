// SPDX-License-Identifier: GPL-3.0-or-later
#include "engine/reach.h"

namespace plinth {

Eigen::Isometry3d top_grasp(const Model& object) {
  const Eigen::Vector3d p_OG = object.centroid();
  const double top = object.mesh.V.col(2).maxCoeff();
  Eigen::Isometry3d X_OT = Eigen::Isometry3d::Identity();
  X_OT.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
  X_OT.translation() = Eigen::Vector3d(p_OG.x(), p_OG.y(), top);
  return X_OT;
}

namespace {

// the pre-place pose: X_WO lifted against gravity
Eigen::Isometry3d preplace(const ReachOptions& options, const Eigen::Isometry3d& X_WO,
                           const Eigen::Vector3d& gravity_W) {
  Eigen::Isometry3d X_WO_pre = X_WO;
  X_WO_pre.translation() -= options.preplace_lift * gravity_W.normalized();
  return X_WO_pre;
}

}  // namespace

ReachResult reach(const ReachOptions& options, const Eigen::Isometry3d& X_OT,
                  const Eigen::Isometry3d& X_WO, const Eigen::Vector3d& gravity_W) {
  ReachResult r;
  const ArmKinematics& arm = *options.arm;
  const Eigen::Isometry3d X_BW = options.X_WB.inverse();
  // the hand at the placement, from the middle of the joint ranges
  const Eigen::Isometry3d X_BT = X_BW * X_WO * X_OT;
  const Eigen::VectorXd middle = 0.5 * (arm.lower() + arm.upper());
  const auto q = arm.inverse(X_BT, middle, options.ik);
  if (!q) {
    return r;
  }
  // and above it, from there
  const auto q_pre = arm.inverse(X_BW * preplace(options, X_WO, gravity_W) * X_OT, *q, options.ik);
  if (!q_pre) {
    return r;
  }
  r.reachable = true;
  r.q = *q;
  r.q_pre = *q_pre;
  return r;
}

bool map_reaches(const ReachOptions& options, const Eigen::Isometry3d& X_OT,
                 const Eigen::Isometry3d& X_WO, const Eigen::Vector3d& gravity_W) {
  if (!options.map) {
    return false;
  }
  const Eigen::Isometry3d X_BW = options.X_WB.inverse();
  return options.map->reachable(X_BW * X_WO * X_OT) &&
         options.map->reachable(X_BW * preplace(options, X_WO, gravity_W) * X_OT);
}

}  // namespace plinth

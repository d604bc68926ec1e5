// SPDX-License-Identifier: GPL-3.0-or-later
#include "kernels/arm_kinematics.h"

#include <algorithm>
#include <cmath>
#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainiksolverpos_lma.hpp>
#include <kdl/chainiksolverpos_nr_jl.hpp>
#include <kdl/chainiksolvervel_pinv.hpp>
#include <random>
#include <stdexcept>

namespace plinth {
namespace {

KDL::Frame to_kdl(const Eigen::Isometry3d& X) {
  const Eigen::Matrix3d R = X.linear();
  const Eigen::Vector3d t = X.translation();
  return KDL::Frame(KDL::Rotation(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0),
                                  R(2, 1), R(2, 2)),
                    KDL::Vector(t.x(), t.y(), t.z()));
}

Eigen::Isometry3d from_kdl(const KDL::Frame& F) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) {
      X.linear()(r, c) = F.M(r, c);
    }
    X.translation()(r) = F.p(r);
  }
  return X;
}

}  // namespace

struct ArmKinematics::Kdl {
  KDL::Chain chain;
  KDL::JntArray lower, upper;
};

ArmKinematics::ArmKinematics(ArmChain chain) : chain_(std::move(chain)), kdl_(new Kdl) {
  dof_ = chain_.dof();
  lower_.resize(dof_);
  upper_.resize(dof_);
  kdl_->lower.resize(unsigned(dof_));
  kdl_->upper.resize(unsigned(dof_));
  // each joint as a KDL segment: the fixed transform to the joint frame, then the motion along
  // the axis there (KDL puts a joint's origin and axis in the parent's frame and the segment's
  // tip after it)
  int k = 0;
  reach_bound_ = chain_reach_bound(chain_);
  for (const ArmJoint& j : chain_.joints) {
    const KDL::Frame F_PJ = to_kdl(j.X_PJ);
    if (j.type == ArmJoint::Type::kFixed) {
      kdl_->chain.addSegment(KDL::Segment(j.name, KDL::Joint(j.name, KDL::Joint::Fixed), F_PJ));
      continue;
    }
    if (!(j.axis.norm() > 0)) {
      throw std::invalid_argument("joint " + j.name + ": zero axis");
    }
    if (!(j.lower <= j.upper)) {
      throw std::invalid_argument("joint " + j.name + ": lower limit above the upper one");
    }
    const Eigen::Vector3d a = j.axis.normalized();
    // the joint at the joint frame's origin, its axis expressed in the parent frame
    const KDL::Vector origin = F_PJ.p, axis = F_PJ.M * KDL::Vector(a.x(), a.y(), a.z());
    const KDL::Joint joint(
        j.name, origin, axis,
        j.type == ArmJoint::Type::kRevolute ? KDL::Joint::RotAxis : KDL::Joint::TransAxis);
    kdl_->chain.addSegment(KDL::Segment(j.name, joint, F_PJ));
    lower_(k) = j.lower;
    upper_(k) = j.upper;
    kdl_->lower(unsigned(k)) = j.lower;
    kdl_->upper(unsigned(k)) = j.upper;
    ++k;
  }
}

ArmKinematics::~ArmKinematics() = default;
ArmKinematics::ArmKinematics(ArmKinematics&&) noexcept = default;

Eigen::Isometry3d ArmKinematics::forward(const Eigen::VectorXd& q) const {
  if (q.size() != dof_) {
    throw std::invalid_argument("forward kinematics: " + std::to_string(q.size()) +
                                " joint values for " + std::to_string(dof_) + " joints");
  }
  KDL::ChainFkSolverPos_recursive fk(kdl_->chain);
  KDL::JntArray jq(static_cast<unsigned>(dof_));
  jq.data = q;
  KDL::Frame F;
  fk.JntToCart(jq, F);
  return from_kdl(F);
}

std::optional<Eigen::VectorXd> ArmKinematics::inverse(const Eigen::Isometry3d& X_BT,
                                                      const Eigen::VectorXd& seed,
                                                      const IkOptions& options) const {
  if (seed.size() != dof_) {
    throw std::invalid_argument("inverse kinematics: a seed of " + std::to_string(seed.size()) +
                                " values for " + std::to_string(dof_) + " joints");
  }
  if (X_BT.translation().norm() > reach_bound_ + options.position_tolerance) {
    return std::nullopt;
  }
  // one solver per call: KDL's solvers keep state
  KDL::ChainFkSolverPos_recursive fk(kdl_->chain);
  KDL::ChainIkSolverVel_pinv vel(kdl_->chain);
  KDL::ChainIkSolverPos_NR_JL ik(kdl_->chain, kdl_->lower, kdl_->upper, fk, vel,
                                 unsigned(options.max_iterations), 1e-9);
  // Levenberg-Marquardt, which converges from far more starts than Newton-Raphson; its answer
  // is turned by whole turns into the limits where a revolute joint allows
  KDL::ChainIkSolverPos_LMA lma(kdl_->chain, 1e-10, options.max_iterations);
  const KDL::Frame target = to_kdl(X_BT);
  std::mt19937_64 rng(0x5eed);
  KDL::JntArray start(static_cast<unsigned>(dof_)), out(static_cast<unsigned>(dof_));
  for (int s = 0; s < options.seeds; ++s) {
    // the seed clamped into the limits, then fixed pseudo-random starts
    for (int k = 0; k < dof_; ++k) {
      const double u = double(rng() >> 11) * 0x1.0p-53;
      start(unsigned(k)) = s == 0 ? std::clamp(seed(k), lower_(k), upper_(k))
                                  : lower_(k) + u * (upper_(k) - lower_(k));
    }
    // (Newton-Raphson with limits only from the given seed: from the others it rarely finds
    // what LMA missed, and costs as much again)
    if (lma.CartToJnt(start, target, out) < 0 && s == 0) {
      ik.CartToJnt(start, target, out);
    }
    int k = 0;
    for (const ArmJoint& j : chain_.joints) {
      if (j.type == ArmJoint::Type::kFixed) {
        continue;
      }
      double& v = out(unsigned(k));
      if (j.type == ArmJoint::Type::kRevolute) {
        while (v > upper_(k) && v - 2 * M_PI >= lower_(k)) {
          v -= 2 * M_PI;
        }
        while (v < lower_(k) && v + 2 * M_PI <= upper_(k)) {
          v += 2 * M_PI;
        }
      }
      ++k;
    }
    // accept only a solution within the limits and the tolerances
    bool inside = true;
    for (int i = 0; i < dof_; ++i) {
      inside =
          inside && out(unsigned(i)) >= lower_(i) - 1e-9 && out(unsigned(i)) <= upper_(i) + 1e-9;
    }
    if (!inside) {
      continue;
    }
    const Eigen::Isometry3d X = forward(out.data);
    const double dp = (X.translation() - X_BT.translation()).norm();
    const double da = Eigen::AngleAxisd(X.linear() * X_BT.linear().transpose()).angle();
    if (dp <= options.position_tolerance && da <= options.angle_tolerance) {
      return Eigen::VectorXd(out.data);
    }
  }
  return std::nullopt;
}

}  // namespace plinth

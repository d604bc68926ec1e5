// SPDX-License-Identifier: GPL-3.0-or-later
#include "kernels/arm_chain.h"

#include <algorithm>
#include <cmath>
#include <optional>

namespace plinth {

int ArmChain::dof() const {
  int n = 0;
  for (const ArmJoint& j : joints) {
    n += j.type != ArmJoint::Type::kFixed ? 1 : 0;
  }
  return n;
}

Eigen::Isometry3d chain_forward(const ArmChain& chain, const double* q) {
  Eigen::Isometry3d X_BT = Eigen::Isometry3d::Identity();
  int k = 0;
  for (const ArmJoint& j : chain.joints) {
    // to the joint's frame, then its motion there
    X_BT = X_BT * j.X_PJ;
    if (j.type == ArmJoint::Type::kRevolute) {
      X_BT.linear() =
          X_BT.linear() * Eigen::AngleAxisd(q[k++], j.axis.normalized()).toRotationMatrix();
    } else if (j.type == ArmJoint::Type::kPrismatic) {
      X_BT.translation() += X_BT.linear() * (q[k++] * j.axis.normalized());
    }
  }
  return X_BT;
}

double chain_reach_bound(const ArmChain& chain) {
  double bound = 0;
  for (const ArmJoint& j : chain.joints) {
    bound += j.X_PJ.translation().norm() +
             (j.type == ArmJoint::Type::kPrismatic
                  ? std::max(std::abs(j.lower), std::abs(j.upper)) * j.axis.norm()
                  : 0.0);
  }
  return bound;
}

namespace {

// the last moving joint's frame J seen from the tool: X_TJ; nullopt without moving joints
std::optional<Eigen::Isometry3d> last_joint_from_tool(const ArmChain& chain,
                                                      const ArmJoint** last_joint) {
  auto last = std::find_if(chain.joints.rbegin(), chain.joints.rend(),
                           [](const ArmJoint& j) { return j.type != ArmJoint::Type::kFixed; });
  if (last == chain.joints.rend()) {
    return std::nullopt;
  }
  *last_joint = &*last;
  Eigen::Isometry3d X_JT = Eigen::Isometry3d::Identity();
  for (auto j = last.base(); j != chain.joints.end(); ++j) {
    X_JT = X_JT * j->X_PJ;
  }
  return X_JT.inverse();
}

}  // namespace

bool chain_rolls_freely(const ArmChain& chain) {
  // the last moving joint: revolute through a whole turn
  const ArmJoint* last = nullptr;
  const std::optional<Eigen::Isometry3d> X_TJ = last_joint_from_tool(chain, &last);
  if (!X_TJ || last->type != ArmJoint::Type::kRevolute ||
      last->upper - last->lower < 2 * M_PI - 1e-9) {
    return false;
  }
  // its axis line in T: along z, through T's origin
  const Eigen::Vector3d a_T = X_TJ->linear() * last->axis.normalized();
  const Eigen::Vector3d o_T = X_TJ->translation();
  return a_T.cross(Eigen::Vector3d::UnitZ()).norm() < 1e-9 && std::hypot(o_T.x(), o_T.y()) < 1e-9;
}

double chain_wrist_offset(const ArmChain& chain) {
  const ArmJoint* last = nullptr;
  const std::optional<Eigen::Isometry3d> X_TJ = last_joint_from_tool(chain, &last);
  return X_TJ && chain_rolls_freely(chain) ? -X_TJ->translation().z() : 0.0;
}

}  // namespace plinth

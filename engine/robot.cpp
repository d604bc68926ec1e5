// SPDX-License-Identifier: GPL-3.0-or-later
#include "engine/robot.h"

#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "engine/error.h"

namespace plinth {

ArmChain read_arm_chain(const std::string& path, const std::string& base_link,
                        const std::string& tool_link) {
  // the file, parsed
  std::ifstream in(path);
  if (!in) {
    throw InputError(path, "cannot open the URDF file");
  }
  std::stringstream text;
  text << in.rdbuf();
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(text.str());
  if (!model) {
    throw InputError(path, "not a valid URDF (urdfdom could not parse it)");
  }
  for (const std::string& name : {base_link, tool_link}) {
    if (!model->getLink(name)) {
      throw InputError(path, "no link named '" + name + "'");
    }
  }

  // the joints from the tool up to the base, then turned round
  std::vector<ArmJoint> joints;
  urdf::LinkConstSharedPtr link = model->getLink(tool_link);
  while (link->name != base_link) {
    const urdf::JointSharedPtr& j = link->parent_joint;
    if (!j) {
      throw InputError(path, "link '" + tool_link + "' is not below link '" + base_link + "'");
    }
    ArmJoint a;
    a.name = j->name;
    const urdf::Pose& o = j->parent_to_joint_origin_transform;
    double qx, qy, qz, qw;
    o.rotation.getQuaternion(qx, qy, qz, qw);
    a.X_PJ.linear() = Eigen::Quaterniond(qw, qx, qy, qz).normalized().toRotationMatrix();
    a.X_PJ.translation() = Eigen::Vector3d(o.position.x, o.position.y, o.position.z);
    a.axis = Eigen::Vector3d(j->axis.x, j->axis.y, j->axis.z);
    switch (j->type) {
      case urdf::Joint::REVOLUTE:
      case urdf::Joint::PRISMATIC:
        if (!j->limits) {
          throw InputError(path, "joint '" + j->name + "' has no limits");
        }
        a.type = j->type == urdf::Joint::REVOLUTE ? ArmJoint::Type::kRevolute
                                                  : ArmJoint::Type::kPrismatic;
        a.lower = j->limits->lower;
        a.upper = j->limits->upper;
        break;
      case urdf::Joint::CONTINUOUS:
        a.type = ArmJoint::Type::kRevolute;
        a.lower = -M_PI;
        a.upper = M_PI;
        break;
      case urdf::Joint::FIXED:
        a.type = ArmJoint::Type::kFixed;
        break;
      default:
        throw InputError(path,
                         "joint '" + j->name +
                             "' is floating, planar or of unknown type; an arm chain has revolute, "
                             "continuous, prismatic and fixed joints only");
    }
    if (a.type != ArmJoint::Type::kFixed && !(a.axis.norm() > 0)) {
      throw InputError(path, "joint '" + j->name + "' has a zero axis");
    }
    if (a.type != ArmJoint::Type::kFixed && !(a.lower <= a.upper)) {
      throw InputError(path, "joint '" + j->name + "' has its lower limit above its upper");
    }
    joints.push_back(a);
    link = model->getLink(j->parent_link_name);
  }
  std::reverse(joints.begin(), joints.end());
  return ArmChain{std::move(joints)};
}

}  // namespace plinth

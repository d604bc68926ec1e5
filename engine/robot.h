// SPDX-License-Identifier: GPL-3.0-or-later
// Robot arms from URDF files (urdfdom): the serial chain between two named links, as the plain
// data kernels/arm_kinematics takes.
#pragma once

#include <string>

#include "kernels/arm_kinematics.h"

namespace plinth {

/// The chain of `path`'s URDF from base_link down to tool_link: its revolute, continuous
/// (limited to one turn, -pi..pi), prismatic and fixed joints in order. Throws InputError naming
/// the file for an unreadable or invalid URDF, a link it does not have, a tool link not below
/// the base link, or a floating or planar joint on the way.
ArmChain read_arm_chain(const std::string& path, const std::string& base_link,
                        const std::string& tool_link);

}  // namespace plinth

// SPDX-License-Identifier: GPL-3.0-or-later
#include "engine/robot.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>

#include "engine/error.h"
#include "tests/test_files.h"

namespace plinth {
namespace {

using ::testing::HasSubstr;

const std::string kUr5 = std::string(PLINTH_ROBOTS) + "/ur5.urdf";

TEST(Robot, TheUr5ChainHasSixRevoluteJointsAndAFixedTool) {
  const ArmChain c = read_arm_chain(kUr5, "base_link", "tool0");
  ASSERT_EQ(c.joints.size(), 7u);
  EXPECT_EQ(c.dof(), 6);
  EXPECT_EQ(c.joints[0].name, "shoulder_pan_joint");
  EXPECT_EQ(c.joints[6].type, ArmJoint::Type::kFixed);
  EXPECT_NEAR(c.joints[1].X_PJ.translation().z(), 0.089159, 1e-12);
  EXPECT_NEAR(c.joints[0].upper, 2 * M_PI, 1e-12);
  // a sub-chain
  EXPECT_EQ(read_arm_chain(kUr5, "link_3", "tool0").dof(), 3);  // the wrist
}

// the message of the InputError read_arm_chain throws
std::string error_of(const std::string& path, const std::string& base, const std::string& tool) {
  try {
    read_arm_chain(path, base, tool);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Robot, BadFilesAndLinksAreErrorsNamingTheFile) {
  EXPECT_THAT(error_of("no/such.urdf", "a", "b"), HasSubstr("no/such.urdf: cannot open"));
  EXPECT_THAT(error_of(kUr5, "base_link", "gripper"), HasSubstr("no link named 'gripper'"));
  EXPECT_THAT(error_of(kUr5, "tool0", "base_link"), HasSubstr("is not below link 'tool0'"));
  const std::string broken = (test::temp_dir() / "broken.urdf").string();
  std::ofstream(broken)
      << "<robot name=\"x\"><link name=\"a\"/><joint name=\"j\" type=\"revolute\">"
         "<parent link=\"a\"/><child link=\"nowhere\"/></joint></robot>";
  EXPECT_THAT(error_of(broken, "a", "a"), HasSubstr(broken + ": not a valid URDF"));
  const std::string floating = (test::temp_dir() / "floating.urdf").string();
  std::ofstream(floating) << "<robot name=\"x\"><link name=\"a\"/><link name=\"b\"/>"
                             "<joint name=\"free\" type=\"floating\"><parent link=\"a\"/>"
                             "<child link=\"b\"/></joint></robot>";
  EXPECT_THAT(error_of(floating, "a", "b"), HasSubstr("joint 'free' is floating"));
}

}  // namespace
}  // namespace plinth

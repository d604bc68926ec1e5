<?xml version="1.0"?>
<!-- SPDX-License-Identifier: GPL-3.0-or-later
     A dual-arm torso in the manner of the paper's HiroNX: a waist joint (+-170 degrees) turning a
     torso that carries two UR5-class arms (the DH table of ur5.urdf) on its shoulders, 0.6 m up
     and 0.2 m to either side, each mounted on its side (its base z pointing outwards, +y for the
     left arm, -y for the right). Arm chains: base_link to left_tool0 or right_tool0.
     Kinematics only: no geometry or inertia. -->
<robot name="dual_arm_torso">
  <link name="base_link"/>
  <link name="torso"/>
  <joint name="waist_joint" type="revolute">
    <parent link="base_link"/>
    <child link="torso"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9670597283903604" upper="2.9670597283903604" effort="100" velocity="1"/>
  </joint>
  <link name="left_base"/>
  <joint name="left_mount" type="fixed">
    <parent link="torso"/>
    <child link="left_base"/>
    <origin xyz="0 0.2 0.6" rpy="-1.5707963267948966 0 0"/>
  </joint>
  <link name="left_link_1"/>
  <joint name="left_shoulder_pan_joint" type="revolute">
    <parent link="left_base"/>
    <child link="left_link_1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.2831853071795862" upper="6.2831853071795862" effort="150" velocity="3.15"/>
  </joint>
  <link name="left_link_2"/>
  <joint name="left_shoulder_lift_joint" type="revolute">
    <parent link="left_link_1"/>
    <child link="left_link_2"/>
    <origin xyz="0 0 0.089159" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.2831853071795862" upper="6.2831853071795862" effort="150" velocity="3.15"/>
  </joint>
  <link name="left_link_3"/>
  <joint name="left_elbow_joint" type="revolute">
    <parent link="left_link_2"/>
    <child link="left_link_3"/>
    <origin xyz="-0.425 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.2831853071795862" upper="6.2831853071795862" effort="150" velocity="3.15"/>
  </joint>
  <link name="left_link_4"/>
  <joint name="left_wrist_1_joint" type="revolute">
    <parent link="left_link_3"/>
    <child link="left_link_4"/>
    <origin xyz="-0.39225 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.2831853071795862" upper="6.2831853071795862" effort="150" velocity="3.15"/>
  </joint>
  <link name="left_link_5"/>
  <joint name="left_wrist_2_joint" type="revolute">
    <parent link="left_link_4"/>
    <child link="left_link_5"/>
    <origin xyz="0 0 0.10915" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.2831853071795862" upper="6.2831853071795862" effort="150" velocity="3.15"/>
  </joint>
  <link name="left_link_6"/>
  <joint name="left_wrist_3_joint" type="revolute">
    <parent link="left_link_5"/>
    <child link="left_link_6"/>
    <origin xyz="0 0 0.09465" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.2831853071795862" upper="6.2831853071795862" effort="150" velocity="3.15"/>
  </joint>
  <link name="left_tool0"/>
  <joint name="left_tool0_joint" type="fixed">
    <parent link="left_link_6"/>
    <child link="left_tool0"/>
    <origin xyz="0 0 0.0823" rpy="0 0 0"/>
  </joint>
  <link name="right_base"/>
  <joint name="right_mount" type="fixed">
    <parent link="torso"/>
    <child link="right_base"/>
    <origin xyz="0 -0.2 0.6" rpy="1.5707963267948966 0 0"/>
  </joint>
  <link name="right_link_1"/>
  <joint name="right_shoulder_pan_joint" type="revolute">
    <parent link="right_base"/>
    <child link="right_link_1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.2831853071795862" upper="6.2831853071795862" effort="150" velocity="3.15"/>
  </joint>
  <link name="right_link_2"/>
  <joint name="right_shoulder_lift_joint" type="revolute">
    <parent link="right_link_1"/>
    <child link="right_link_2"/>
    <origin xyz="0 0 0.089159" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.2831853071795862" upper="6.2831853071795862" effort="150" velocity="3.15"/>
  </joint>
  <link name="right_link_3"/>
  <joint name="right_elbow_joint" type="revolute">
    <parent link="right_link_2"/>
    <child link="right_link_3"/>
    <origin xyz="-0.425 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.2831853071795862" upper="6.2831853071795862" effort="150" velocity="3.15"/>
  </joint>
  <link name="right_link_4"/>
  <joint name="right_wrist_1_joint" type="revolute">
    <parent link="right_link_3"/>
    <child link="right_link_4"/>
    <origin xyz="-0.39225 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.2831853071795862" upper="6.2831853071795862" effort="150" velocity="3.15"/>
  </joint>
  <link name="right_link_5"/>
  <joint name="right_wrist_2_joint" type="revolute">
    <parent link="right_link_4"/>
    <child link="right_link_5"/>
    <origin xyz="0 0 0.10915" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.2831853071795862" upper="6.2831853071795862" effort="150" velocity="3.15"/>
  </joint>
  <link name="right_link_6"/>
  <joint name="right_wrist_3_joint" type="revolute">
    <parent link="right_link_5"/>
    <child link="right_link_6"/>
    <origin xyz="0 0 0.09465" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.2831853071795862" upper="6.2831853071795862" effort="150" velocity="3.15"/>
  </joint>
  <link name="right_tool0"/>
  <joint name="right_tool0_joint" type="fixed">
    <parent link="right_link_6"/>
    <child link="right_tool0"/>
    <origin xyz="0 0 0.0823" rpy="0 0 0"/>
  </joint>
</robot>

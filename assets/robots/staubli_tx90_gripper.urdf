<?xml version="1.0"?>
<!--
  Staubli TX90 (seed 002's arms) with a parallel gripper (dual-arm's default arm), written for Gauntlet from the joint origins, axes, limits,
  velocities and efforts of ROS-Industrial's staubli_experimental `staubli_tx90_support`
  package as ../shared/REFERENCES.md quotes them (floor mounted): joint origins in the parent
  link frame, no rotations; tool0 at link_6. That package describes collision by meshes only:
  here every link is a cylinder along the segment to the next joint (radii assumed, 0.05-0.10 m);
  masses and inertias are assumptions (the package has none usable), used by nothing but the
  simulation's dynamics. The gripper is the UR3e file's (ur3e_gripper.urdf): a 0.09 x 0.04 x 0.10 m
  body on the flange, its grasp point (tcp) 0.14 m along the flange's z axis - an assumption.
  The same arm without the gripper: staubli_tx90.urdf.
-->
<robot name="staubli_tx90_gripper">
  <link name="base_link">
    <inertial><mass value="20.0"/><origin xyz="0 0 0.2390"/><inertia ixx="0.5" iyy="0.5" izz="0.3" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0 0 0.2390"/><geometry><cylinder radius="0.12" length="0.4780"/></geometry></collision>
  </link>
  <link name="link_1">
    <inertial><mass value="12.0"/><origin xyz="0.02500 0.00000 0.00000"/><inertia ixx="0.05" iyy="0.05" izz="0.05" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0.02500 0.00000 0.00000" rpy="-0.0000000000 1.5707963268 0"/><geometry><cylinder radius="0.1" length="0.05000"/></geometry></collision>
  </link>
  <link name="link_2">
    <inertial><mass value="10.0"/><origin xyz="0.00000 0.02500 0.21250"/><inertia ixx="0.05" iyy="0.05" izz="0.05" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0.00000 0.02500 0.21250" rpy="-0.1171087446 0.0000000000 0"/><geometry><cylinder radius="0.09" length="0.42793"/></geometry></collision>
  </link>
  <link name="link_3">
    <inertial><mass value="6.0"/><origin xyz="0.00000 0.00000 0.00000"/><inertia ixx="0.05" iyy="0.05" izz="0.05" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><geometry><sphere radius="0.08"/></geometry></collision>
  </link>
  <link name="link_4">
    <inertial><mass value="4.0"/><origin xyz="0.00000 0.00000 0.21250"/><inertia ixx="0.05" iyy="0.05" izz="0.05" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0.00000 0.00000 0.21250" rpy="-0.0000000000 0.0000000000 0"/><geometry><cylinder radius="0.07" length="0.42500"/></geometry></collision>
  </link>
  <link name="link_5">
    <inertial><mass value="2.0"/><origin xyz="0.00000 0.00000 0.05000"/><inertia ixx="0.05" iyy="0.05" izz="0.05" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0.00000 0.00000 0.05000" rpy="-0.0000000000 0.0000000000 0"/><geometry><cylinder radius="0.06" length="0.10000"/></geometry></collision>
  </link>
  <link name="link_6">
    <inertial><mass value="0.5"/><origin xyz="0.00000 0.00000 0.01000"/><inertia ixx="0.05" iyy="0.05" izz="0.05" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0.00000 0.00000 0.01000" rpy="-0.0000000000 0.0000000000 0"/><geometry><cylinder radius="0.04" length="0.02000"/></geometry></collision>
  </link>
  <link name="tool0"/>
  <link name="gripper_link">
    <inertial><mass value="0.5"/><origin xyz="0 0 0.06"/><inertia ixx="0.0006" iyy="0.0006" izz="0.0003" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0 0 0.05"/><geometry><box size="0.09 0.04 0.10"/></geometry></collision>
  </link>
  <link name="tcp"/>
  <joint name="joint_1" type="revolute">
    <parent link="base_link"/><child link="link_1"/>
    <origin xyz="0 0 0.478" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-3.1415926536" upper="3.1415926536" velocity="6.9813170080" effort="318"/>
  </joint>
  <joint name="joint_2" type="revolute">
    <parent link="link_1"/><child link="link_2"/>
    <origin xyz="0.05 0 0" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-2.2689280276" upper="2.5743606467" velocity="6.9813170080" effort="166"/>
  </joint>
  <joint name="joint_3" type="revolute">
    <parent link="link_2"/><child link="link_3"/>
    <origin xyz="0 0.05 0.425" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-2.5307274154" upper="2.5307274154" velocity="7.5049157836" effort="76"/>
  </joint>
  <joint name="joint_4" type="revolute">
    <parent link="link_3"/><child link="link_4"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-4.7123889804" upper="4.7123889804" velocity="9.4247779608" effort="34"/>
  </joint>
  <joint name="joint_5" type="revolute">
    <parent link="link_4"/><child link="link_5"/>
    <origin xyz="0 0 0.425" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-2.0071286398" upper="2.4434609528" velocity="8.2903139470" effort="29"/>
  </joint>
  <joint name="joint_6" type="revolute">
    <parent link="link_5"/><child link="link_6"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-4.7123889804" upper="4.7123889804" velocity="13.2645023152" effort="11"/>
  </joint>
  <joint name="joint_6-tool0" type="fixed"><parent link="link_6"/><child link="tool0"/><origin xyz="0 0 0" rpy="0 0 0"/></joint>
  <joint name="gripper_mount" type="fixed">
    <parent link="tool0"/><child link="gripper_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <joint name="tcp_offset" type="fixed">
    <parent link="gripper_link"/><child link="tcp"/>
    <origin xyz="0 0 0.14" rpy="0 0 0"/>
  </joint>
</robot>

<?xml version="1.0"?>
<!--
  Staubli TX60, the nearest published model to seed 001's RX60 (the RX60's own dimensions are
  not in a public description; the TX60 is its successor of the same size class), written for
  Gauntlet from ROS-Industrial's staubli_experimental `staubli_tx60_support` package as
  ../shared/REFERENCES.md quotes it: joint origins in the parent link frame, no rotations;
  limits and velocities as published there; efforts are NOT published there and are assumed
  (150 150 60 20 20 10 N m). Collision: a cylinder per link along the segment to the next joint
  (radii assumed); masses and inertias assumed.
-->
<robot name="staubli_tx60">
  <link name="base_link">
    <inertial><mass value="20.0"/><origin xyz="0 0 0.1875"/><inertia ixx="0.5" iyy="0.5" izz="0.3" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0 0 0.1875"/><geometry><cylinder radius="0.09" length="0.3750"/></geometry></collision>
  </link>
  <link name="link_1">
    <inertial><mass value="6.0"/><origin xyz="0.00000 0.10875 0.00000"/><inertia ixx="0.05" iyy="0.05" izz="0.05" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0.00000 0.10875 0.00000" rpy="-1.5707963268 0.0000000000 0"/><geometry><cylinder radius="0.08" length="0.21750"/></geometry></collision>
  </link>
  <link name="link_2">
    <inertial><mass value="5.0"/><origin xyz="0.00000 0.00000 0.14500"/><inertia ixx="0.05" iyy="0.05" izz="0.05" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0.00000 0.00000 0.14500" rpy="-0.0000000000 0.0000000000 0"/><geometry><cylinder radius="0.07" length="0.29000"/></geometry></collision>
  </link>
  <link name="link_3">
    <inertial><mass value="3.0"/><origin xyz="0.00000 -0.09875 0.00000"/><inertia ixx="0.05" iyy="0.05" izz="0.05" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0.00000 -0.09875 0.00000" rpy="1.5707963268 0.0000000000 0"/><geometry><cylinder radius="0.06" length="0.19750"/></geometry></collision>
  </link>
  <link name="link_4">
    <inertial><mass value="2.0"/><origin xyz="0.00000 0.00000 0.15500"/><inertia ixx="0.05" iyy="0.05" izz="0.05" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0.00000 0.00000 0.15500" rpy="-0.0000000000 0.0000000000 0"/><geometry><cylinder radius="0.05" length="0.31000"/></geometry></collision>
  </link>
  <link name="link_5">
    <inertial><mass value="1.0"/><origin xyz="0.00000 0.00000 0.03500"/><inertia ixx="0.05" iyy="0.05" izz="0.05" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0.00000 0.00000 0.03500" rpy="-0.0000000000 0.0000000000 0"/><geometry><cylinder radius="0.045" length="0.07000"/></geometry></collision>
  </link>
  <link name="link_6">
    <inertial><mass value="0.3"/><origin xyz="0.00000 0.00000 0.01000"/><inertia ixx="0.05" iyy="0.05" izz="0.05" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0.00000 0.00000 0.01000" rpy="-0.0000000000 0.0000000000 0"/><geometry><cylinder radius="0.035" length="0.02000"/></geometry></collision>
  </link>
  <link name="tool0"/>
  <joint name="joint_1" type="revolute">
    <parent link="base_link"/><child link="link_1"/>
    <origin xyz="0 0 0.375" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-3.1415926536" upper="3.1415926536" velocity="7.5921822462" effort="150"/>
  </joint>
  <joint name="joint_2" type="revolute">
    <parent link="link_1"/><child link="link_2"/>
    <origin xyz="0 0.2175 0" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-2.2252947963" upper="2.2252947963" velocity="7.1558499332" effort="150"/>
  </joint>
  <joint name="joint_3" type="revolute">
    <parent link="link_2"/><child link="link_3"/>
    <origin xyz="0 0 0.29" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-2.4870941841" upper="2.4870941841" velocity="9.4247779608" effort="60"/>
  </joint>
  <joint name="joint_4" type="revolute">
    <parent link="link_3"/><child link="link_4"/>
    <origin xyz="0 -0.1975 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-4.7123889804" upper="4.7123889804" velocity="17.3660260573" effort="20"/>
  </joint>
  <joint name="joint_5" type="revolute">
    <parent link="link_4"/><child link="link_5"/>
    <origin xyz="0 0 0.31" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-2.1380283337" upper="2.3125612589" velocity="18.5877565337" effort="20"/>
  </joint>
  <joint name="joint_6" type="revolute">
    <parent link="link_5"/><child link="link_6"/>
    <origin xyz="0 0 0.07" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-4.7123889804" upper="4.7123889804" velocity="25.2200076913" effort="10"/>
  </joint>
  <joint name="joint_6-tool0" type="fixed"><parent link="link_6"/><child link="tool0"/><origin xyz="0 0 0" rpy="0 0 0"/></joint>
</robot>

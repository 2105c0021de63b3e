<?xml version="1.0"?>
<!--
  Staubli TX90 (seed 002's arms) carrying a Schunk SDH (dual-hand's arm B): the arm as in
  staubli_tx90_gripper.urdf (ROS-Industrial's staubli_tx90_support joint origins, axes, limits,
  velocities and efforts as ../shared/REFERENCES.md quotes them; cylinders per link, assumed
  masses), and instead of the gripper the hand of assets/hands/sdh.toml on an angled adapter:
  the palm frame `sdh_palm` (sdh.toml's frame, ipa320's sdh_palm_link: z along the fingers,
  the two fingers on +x, the thumb on -x) turned from the flange by rpy (0, 45 deg, 0) - with
  the arm at dual-hand's home (the flange pointing down, tilted 45 deg back toward the base)
  the fingers point straight down - and 0.02 m out (the adapter). Both are assumptions (seed
  002 mounts its hands through an EN ISO 9404-1-50 interface, adapter not described). For the
  arms' collision guard the hand is two boxes: its palm (sdh.toml's, 0.09 x 0.09 x 0.074 m)
  and its fingers (the box that holds their capsules both open and closed in dual-hand's glove
  postures for arm B, from sdh.toml's kinematics, Table 2). What the fingers touch is the
  hand's physics (rapier), not the guard's. `tcp` is the grasp point: on the line between the
  thumb's base and the two fingers' (where the three meet closing alike), at the fingertips'
  height in the open posture - what the operator aims at the can.
  Licence: Apache-2.0, as Gauntlet.
-->
<robot name="staubli_tx90_sdh">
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
  <link name="sdh_adapter">
    <inertial><mass value="0.2"/><origin xyz="0 0 0.01"/><inertia ixx="0.0002" iyy="0.0002" izz="0.0002" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0 0 0.01"/><geometry><cylinder radius="0.04" length="0.02"/></geometry></collision>
  </link>
  <link name="sdh_palm">
    <inertial><mass value="1.95"/><origin xyz="0 0 0.06"/><inertia ixx="0.004" iyy="0.004" izz="0.002" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0 0 0.037"/><geometry><box size="0.09 0.09 0.074"/></geometry></collision>
    <collision><origin xyz="-0.009 0 0.15835"/><geometry><box size="0.1692 0.098 0.1997"/></geometry></collision>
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
  <joint name="sdh_mount" type="fixed">
    <parent link="tool0"/><child link="sdh_adapter"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <joint name="sdh_adapter-palm" type="fixed">
    <parent link="sdh_adapter"/><child link="sdh_palm"/>
    <origin xyz="0 0 0.02" rpy="0 0.7853981634 0"/>
  </joint>
  <joint name="sdh_grasp_point" type="fixed">
    <parent link="sdh_palm"/><child link="tcp"/>
    <origin xyz="-0.0095 0 0.2422" rpy="0 0 0"/>
  </joint>
</robot>

<?xml version="1.0"?>
<!--
  Staubli TX90 (seed 002's arms) carrying a Schunk SAH (dual-hand's arm A): the arm as in
  staubli_tx90_gripper.urdf (ROS-Industrial's staubli_tx90_support joint origins, axes, limits,
  velocities and efforts as ../shared/REFERENCES.md quotes them; cylinders per link, assumed
  masses), and instead of the gripper the hand of assets/hands/sah.toml on an angled adapter:
  the palm frame `sah_palm` (sah.toml's frame: z along the fingers, the grasp side -y, the
  thumb on +x) turned from the flange by rpy (-45 deg, 0, 90 deg) - with the arm at dual-hand's
  home (the flange pointing down, tilted 45 deg back toward the base) the palm faces down and
  the fingers point back toward the base, level - and 0.02 m out (the adapter). Both are
  assumptions (seed 002 mounts its hands through an EN ISO 9404-1-50 interface, adapter not
  described). For the arms' collision guard the hand is two boxes: its palm
  (sah.toml's, 0.10 x 0.034 x 0.12 m) and its fingers and thumb (the box that holds their
  capsules in dual-hand's closed glove posture, from sah.toml's kinematics: curled, they reach
  85 mm below the palm's mid-plane). Open, the fingers lie near the palm's plane and reach
  further along it (0.255 m from the palm frame) and the thumb sideways (0.127 m along palm x),
  outside the box but never below it: a push into the table stops the arm with the lowest
  point of the hand, open or closed, at the guard's margin or higher. What the fingers
  touch is the hand's physics (rapier), not the guard's. `tcp` is the grasp point: 20 mm back
  toward the wrist from the midpoint of the thumb's and the middle finger's tips in
  dual-hand's closed glove posture, in the palm frame - what the operator aims at the prism.
  Licence: Apache-2.0, as Gauntlet.
-->
<robot name="staubli_tx90_sah">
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
  <link name="sah_adapter">
    <inertial><mass value="0.2"/><origin xyz="0 0 0.01"/><inertia ixx="0.0002" iyy="0.0002" izz="0.0002" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0 0 0.01"/><geometry><cylinder radius="0.04" length="0.02"/></geometry></collision>
  </link>
  <link name="sah_palm">
    <inertial><mass value="2.2"/><origin xyz="0 0 0.06"/><inertia ixx="0.004" iyy="0.004" izz="0.002" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0 0 0.06"/><geometry><box size="0.10 0.034 0.12"/></geometry></collision>
    <collision><origin xyz="0.0015 -0.037 0.0905"/><geometry><box size="0.089 0.096 0.133"/></geometry></collision>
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
  <joint name="sah_mount" type="fixed">
    <parent link="tool0"/><child link="sah_adapter"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <joint name="sah_adapter-palm" type="fixed">
    <parent link="sah_adapter"/><child link="sah_palm"/>
    <origin xyz="0 0 0.02" rpy="-0.7853981634 0 1.5707963268"/>
  </joint>
  <joint name="sah_grasp_point" type="fixed">
    <parent link="sah_palm"/><child link="tcp"/>
    <origin xyz="0.0034 -0.0302 0.0951" rpy="0 0 0"/>
  </joint>
</robot>

<?xml version="1.0"?>
<!--
  UR3e with a parallel gripper, written for Gauntlet from Universal Robots' published DH
  parameters (../shared/REFERENCES.md, "UR3e arm"; all theta offsets 0).

  Joint i's origin is the DH transform of the previous row's (a, alpha) followed by this row's
  d:  Tx(a[i-1]) Rx(alpha[i-1]) Tz(d[i]),  i.e. xyz = (a[i-1], -sin(alpha[i-1]) d[i],
  cos(alpha[i-1]) d[i]) and rpy = (alpha[i-1], 0, 0); every joint turns about its local z.
  So forward kinematics from this file equals the standard DH product (tested).

  Limits: position +-360 deg (elbow +-180 deg as in UR's ROS 2 description), velocity 180 deg/s
  for joints 1-3 and 360 deg/s for 4-6, effort 56 56 28 12 12 12 N m. Masses and centres of
  mass from the same table. Collision geometry is primitive (cylinders, boxes), sized from the
  link lengths; the gripper (seed 000's "Easy Gripper") is modelled as a 0.14 m long body whose
  grasp point (tcp) sits 0.14 m along the flange's z axis - an assumption, documented here.
-->
<robot name="ur3e_gripper">
  <link name="base_link">
    <inertial><mass value="2.0"/><origin xyz="0 0 0.03"/><inertia ixx="0.003" iyy="0.003" izz="0.003" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0 0 0.04"/><geometry><cylinder radius="0.065" length="0.08"/></geometry></collision>
  </link>
  <link name="shoulder_link">
    <inertial><mass value="1.98"/><origin xyz="0 -0.02 0"/><inertia ixx="0.0081" iyy="0.0081" izz="0.0042" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><geometry><cylinder radius="0.06" length="0.12"/></geometry></collision>
  </link>
  <link name="upper_arm_link">
    <inertial><mass value="3.4445"/><origin xyz="0.13 0 0.1157"/><inertia ixx="0.0217" iyy="0.0217" izz="0.0061" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="-0.1218 0 0.12" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.05" length="0.2436"/></geometry></collision>
  </link>
  <link name="forearm_link">
    <inertial><mass value="1.437"/><origin xyz="0.05 0 0.0238"/><inertia ixx="0.0065" iyy="0.0065" izz="0.0025" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="-0.1066 0 0.03" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.04" length="0.2132"/></geometry></collision>
  </link>
  <link name="wrist_1_link">
    <inertial><mass value="0.871"/><origin xyz="0 0 0.01"/><inertia ixx="0.0013" iyy="0.0013" izz="0.0013" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><geometry><cylinder radius="0.035" length="0.09"/></geometry></collision>
  </link>
  <link name="wrist_2_link">
    <inertial><mass value="0.805"/><origin xyz="0 0 0.01"/><inertia ixx="0.0012" iyy="0.0012" izz="0.0012" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><geometry><cylinder radius="0.035" length="0.09"/></geometry></collision>
  </link>
  <link name="wrist_3_link">
    <inertial><mass value="0.261"/><origin xyz="0 0 -0.02"/><inertia ixx="0.0002" iyy="0.0002" izz="0.0002" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0 0 -0.02"/><geometry><cylinder radius="0.032" length="0.04"/></geometry></collision>
  </link>
  <link name="tool0"/>
  <link name="gripper_link">
    <inertial><mass value="0.5"/><origin xyz="0 0 0.06"/><inertia ixx="0.0006" iyy="0.0006" izz="0.0003" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0 0 0.05"/><geometry><box size="0.09 0.04 0.10"/></geometry></collision>
  </link>
  <link name="tcp"/>

  <joint name="shoulder_pan_joint" type="revolute">
    <parent link="base_link"/><child link="shoulder_link"/>
    <origin xyz="0 0 0.15185" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" velocity="3.141592653589793" effort="56"/>
  </joint>
  <joint name="shoulder_lift_joint" type="revolute">
    <parent link="shoulder_link"/><child link="upper_arm_link"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" velocity="3.141592653589793" effort="56"/>
  </joint>
  <joint name="elbow_joint" type="revolute">
    <parent link="upper_arm_link"/><child link="forearm_link"/>
    <origin xyz="-0.24355 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" velocity="3.141592653589793" effort="28"/>
  </joint>
  <joint name="wrist_1_joint" type="revolute">
    <parent link="forearm_link"/><child link="wrist_1_link"/>
    <origin xyz="-0.2132 0 0.13105" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" velocity="6.283185307179586" effort="12"/>
  </joint>
  <joint name="wrist_2_joint" type="revolute">
    <parent link="wrist_1_link"/><child link="wrist_2_link"/>
    <origin xyz="0 -0.08535 0" rpy="1.5707963267948966 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" velocity="6.283185307179586" effort="12"/>
  </joint>
  <joint name="wrist_3_joint" type="revolute">
    <parent link="wrist_2_link"/><child link="wrist_3_link"/>
    <origin xyz="0 0.0921 0" rpy="-1.5707963267948966 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" velocity="6.283185307179586" effort="12"/>
  </joint>
  <joint name="flange" type="fixed">
    <parent link="wrist_3_link"/><child link="tool0"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <joint name="gripper_mount" type="fixed">
    <parent link="tool0"/><child link="gripper_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <joint name="tcp_offset" type="fixed">
    <parent link="gripper_link"/><child link="tcp"/>
    <origin xyz="0 0 0.14" rpy="0 0 0"/>
  </joint>
</robot>

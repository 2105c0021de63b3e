<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>gauntlet_msgs</name>
  <version>0.1.0</version>
  <description>The message types of Gauntlet's recordings that ROS 2 has no standard type for:
    supervisor decisions, configuration-guard verdicts and pose-servo events; and the
    operator-robot link's command, status, collision-check service and the hand's preshape and
    grasp actions. Build it in a ROS 2 workspace so that `ros2 bag play` can publish every topic
    of a Gauntlet recording and ROS 2 nodes on rmw_zenoh can talk to `gauntlet robot`.</description>
  <maintainer email="gauntlet@example.org">Gauntlet developers</maintainer>
  <license>Apache-2.0</license>

  <buildtool_depend>ament_cmake</buildtool_depend>
  <buildtool_depend>rosidl_default_generators</buildtool_depend>
  <depend>std_msgs</depend>
  <depend>builtin_interfaces</depend>
  <depend>action_msgs</depend>
  <exec_depend>rosidl_default_runtime</exec_depend>
  <member_of_group>rosidl_interface_packages</member_of_group>

  <export>
    <build_type>ament_cmake</build_type>
  </export>
</package>

cmake_minimum_required(VERSION 3.8)
project(gauntlet_msgs)

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(std_msgs REQUIRED)
find_package(builtin_interfaces REQUIRED)
find_package(action_msgs REQUIRED)

rosidl_generate_interfaces(${PROJECT_NAME}
  "msg/SupervisorDecision.msg"
  "msg/GuardVerdict.msg"
  "msg/ServoEvent.msg"
  "msg/JointVelocityCommand.msg"
  "msg/RobotStatus.msg"
  "srv/CheckConfiguration.srv"
  "action/Preshape.action"
  "action/Grasp.action"
  DEPENDENCIES std_msgs builtin_interfaces action_msgs
)

ament_package()

# The eeball_msgs package for a ROS 2 workspace (colcon build): the messages eeball's bridge
# publishes. eeball itself does not build this file; it speaks the same types over DDS
# (src/eeball/ros2/idl/eeball_msgs.idl).
cmake_minimum_required(VERSION 3.8)
project(eeball_msgs)

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(builtin_interfaces REQUIRED)
find_package(geometry_msgs REQUIRED)
find_package(std_msgs REQUIRED)

rosidl_generate_interfaces(${PROJECT_NAME}
  "msg/BallPercept.msg"
  "msg/BallModel.msg"
  DEPENDENCIES builtin_interfaces geometry_msgs std_msgs)

ament_export_dependencies(rosidl_default_runtime)
ament_package()

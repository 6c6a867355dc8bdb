# ROS 2 interface package for the cp-dds-bridge topics. Not part of the
# cpobu build: copy this folder into a ROS 2 workspace (src/) and colcon build.
# msg/*.msg are checked against ../../idl/cpobu_msgs.idl by
# test/dds/check_ros2_msgs.py.
cmake_minimum_required(VERSION 3.8)
project(cpobu_msgs)
find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
rosidl_generate_interfaces(${PROJECT_NAME}
  msg/BridgeStatus.msg
  msg/CameraFrame.msg
  msg/CameraModel.msg
  msg/Detection.msg
  msg/Detections.msg
  msg/EgoCycle.msg
  msg/FusedObject.msg
  msg/FusedObjects.msg
  msg/Grant.msg
  msg/LinkStat.msg
  msg/LinkStats.msg
  msg/VehicleState.msg)
ament_package()

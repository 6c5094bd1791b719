<?xml version="1.0"?>
<!-- Only so roslaunch can find softservo-sim-node (docs/ros.md): softservo
     is built with CMake, not catkin. Put this directory on ROS_PACKAGE_PATH. -->
<package format="2">
  <name>softservo_sim</name>
  <version>0.1.0</version>
  <description>softservo-sim-node: the simulated world of a softservo pipeline file as a ROS 1 node</description>
  <maintainer email="softservo@example.org">softservo</maintainer>
  <license>see the softservo sources</license>
</package>

<!-- The simulated world of a softservo pipeline file as a ROS node.
       ROS_PACKAGE_PATH=$PWD/tools/ros_launch:$ROS_PACKAGE_PATH \
         roslaunch softservo_sim sim_node.launch config:=$PWD/configs/sim_point_2dof_vision.toml
     roslaunch starts a roscore when none runs at ROS_MASTER_URI. The host then
     runs anywhere that master is reachable:
       build/bin/softservo run configs/ros/sim_point_2dof.toml -&#45;clock wall -->
<launch>
  <arg name="config" doc="pipeline file whose [world], [camera] and [[robots]] are served"/>
  <arg name="ns" default="/sim" doc="topic namespace (NS/camera/image, NS/robots0/pose, ...)"/>
  <arg name="command_timeout" default="0.1" doc="s: a robot without a newer command is held at rest"/>
  <arg name="options" default="" doc="more options, e.g. -&#45;set world.camera.noise_px=0.5"/>
  <node pkg="softservo_sim" type="softservo-sim-node" name="softservo_sim" output="screen" required="true"
        args="$(arg config) --ns $(arg ns) --command-timeout $(arg command_timeout) $(arg options)"/>
</launch>

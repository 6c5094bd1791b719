// The ROS 2 plugin library, on Eclipse Cyclone DDS: `ros2.camera`,
// `ros2.points`, `ros2.velocity`, `ros2.telemetry` (docs/ros2.md). Each
// constructs without touching DDS (so inspect, validate and conformance's
// declaration checks work anywhere) and joins the domain in its start-like
// call.
#include "ros2_camera.hpp"
#include "ros2_points.hpp"
#include "ros2_telemetry.hpp"
#include "ros2_velocity.hpp"

#include <softservo/plugin.hpp>

using softservo::describe;
using namespace softservo::ros2;

SOFTSERVO_PLUGIN(
    softservo_ros2,
    describe<Ros2Camera>("ros2.camera", "1.0.0",
                         "frames from a ROS 2 sensor_msgs/msg/Image topic over DDS (header stamp as frame time)",
                         Ros2Camera::params()),
    describe<Ros2Points>(
        "ros2.points", "1.0.0",
        "tracked points from a ROS 2 geometry_msgs/msg/PolygonStamped topic (u, v in px; NaN = invalid)",
        Ros2Points::params(), {"needs-peer"}),
    describe<Ros2VelocityRobot>("ros2.velocity", "1.0.0",
                                "velocity commands (TwistStamped or Float64MultiArray) out, state (PoseStamped or "
                                "JointState) in, over ROS 2 (DDS)",
                                Ros2VelocityRobot::params()),
    describe<Ros2Telemetry>(
        "ros2.telemetry", "1.0.0",
        "publishes η, Δη, u, Â, H, the points, rviz markers and the run state as ROS 2 topics while "
        "the run goes on (and the overlay image when asked)",
        Ros2Telemetry::params()))

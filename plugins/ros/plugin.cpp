// The ROS 1 plugin library: `ros.camera`, `ros.points`, `ros.velocity`,
// `ros.telemetry` (docs/ros.md). Each constructs without a ROS master (so inspect, validate
// and conformance's declaration checks work anywhere) and connects in its
// start-like call.
#include "ros_camera.hpp"
#include "ros_points.hpp"
#include "ros_telemetry.hpp"
#include "ros_velocity.hpp"

#include <softservo/plugin.hpp>

using softservo::describe;
using namespace softservo::ros;

SOFTSERVO_PLUGIN(
    softservo_ros,
    describe<RosCamera>(
        "ros.camera", "1.0.0",
        "frames from a sensor_msgs/Image topic (image_transport, cv_bridge; header stamp as frame time)",
        RosCamera::params()),
    describe<RosPoints>("ros.points", "1.0.0",
                        "tracked points from a geometry_msgs/PolygonStamped topic (u, v in px; NaN = invalid)",
                        RosPoints::params(), {"needs-peer"}),
    describe<RosVelocityRobot>(
        "ros.velocity", "1.0.0",
        "velocity commands (TwistStamped or Float64MultiArray) out, state (PoseStamped or JointState) in, over ROS 1",
        RosVelocityRobot::params()),
    describe<RosTelemetry>("ros.telemetry", "1.0.0",
                           "publishes η, Δη, u, Â, H, the points and the run state as topics while the run goes on "
                           "(and the overlay image when asked)",
                           RosTelemetry::params()))

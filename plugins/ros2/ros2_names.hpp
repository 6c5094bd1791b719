// How a ROS 2 node names things on DDS, as rmw_cyclonedds_cpp (and every
// other rmw) does it — plain functions, no DDS, so they are unit-tested
// without a participant. docs/ros2.md cites the sources.
//
//   * A ROS 2 topic `/a/b` is the DDS topic `rt/a/b` ("rt" = ROS topic;
//     rmw_cyclonedds_cpp's ROS_TOPIC_PREFIX and make_fqtopic). softservo's
//     nodes live in the root namespace, so a relative `a/b` is `/a/b`.
//   * A message type `pkg/msg/T` is the DDS type `pkg::msg::dds_::T_`: the
//     IDL in plugins/ros2/idl nests every struct in modules pkg, msg, dds_
//     and ends its name with `_`, and idlc names the type after that path.
//   * The domain is ROS_DOMAIN_ID (rcl's rcl_get_default_domain_id: unset
//     or empty = 0, otherwise an integer, strtoul base 0).
#pragma once

#include <cstdint>
#include <string>

namespace softservo::ros2 {

// "" when `name` is a valid ROS 2 topic name, else why not (the rules of
// rcl's name validation: only letters, digits, '_' and '/'; no "//", no
// trailing '/'; no token starting with a digit).
std::string topic_name_error(const std::string& name);

// "/a/b" or "a/b" → "rt/a/b".
std::string dds_topic(const std::string& ros_topic);

// "sensor_msgs/msg/Image" → "sensor_msgs::msg::dds_::Image_".
std::string dds_type(const std::string& ros_type);

// The domain of ROS_DOMAIN_ID (0 when unset or empty). Throws
// std::invalid_argument naming the variable when it is not a number
// in 0..232 (the largest domain a DDS port mapping allows).
std::uint32_t ros_domain_id(const char* env_value);

}  // namespace softservo::ros2

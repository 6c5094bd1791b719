#include "ros2_names.hpp"

#include <cctype>
#include <cerrno>
#include <cstdlib>
#include <stdexcept>

namespace softservo::ros2 {

std::string topic_name_error(const std::string& name) {
  if (name.empty()) return "a topic name is needed";
  if (name.size() > 1 && name.back() == '/') return "'" + name + "' ends with '/'";
  if (name == "/") return "'/' is a namespace, not a topic";
  for (std::size_t i = 0; i < name.size(); ++i) {
    const char c = name[i];
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '/'))
      return "'" + name + "' has '" + std::string(1, c) + "': ROS 2 names have letters, digits, '_' and '/' only";
    if (c == '/' && i + 1 < name.size() && name[i + 1] == '/') return "'" + name + "' has '//'";
    const bool token_start = i == 0 || name[i - 1] == '/';
    if (token_start && std::isdigit(static_cast<unsigned char>(c)))
      return "'" + name + "': a name token may not start with a digit";
  }
  return "";
}

std::string dds_topic(const std::string& ros_topic) {
  return "rt" + (ros_topic.rfind('/', 0) == 0 ? ros_topic : "/" + ros_topic);
}

std::string dds_type(const std::string& ros_type) {
  const auto a = ros_type.find('/'), b = ros_type.rfind('/');
  if (a == std::string::npos || a == b) return ros_type;
  return ros_type.substr(0, a) + "::" + ros_type.substr(a + 1, b - a - 1) + "::dds_::" + ros_type.substr(b + 1) + "_";
}

std::uint32_t ros_domain_id(const char* env_value) {
  if (!env_value || !*env_value) return 0;
  char* end = nullptr;
  errno = 0;
  const unsigned long v = std::strtoul(env_value, &end, 0);
  if (*end != '\0' || errno == ERANGE || env_value[0] == '-')
    throw std::invalid_argument(std::string("ROS_DOMAIN_ID '") + env_value + "' is not an integral number");
  if (v > 232)
    throw std::invalid_argument(std::string("ROS_DOMAIN_ID ") + env_value +
                                " is out of range (0..232; ROS 2 recommends 0..101 on Linux)");
  return static_cast<std::uint32_t>(v);
}

}  // namespace softservo::ros2

// The keys only ROS 2 parts have, declared once for all of them.
#pragma once

#include <softservo/settings.hpp>

#include <string>

namespace softservo::ros2 {

// `qos` of a subscribing part: which of ROS 2's profiles it subscribes with
// (dds_endpoint.hpp). `fallback` is the part's default.
template <class S>
ParamSpec& declare_qos(SettingsSpec<S>& s, std::string S::*member, const char* fallback, const char* what) {
  return s.field("qos", member)
      .def(fallback)
      .one_of({"default", "sensor_data"})
      .doc(std::string("QoS of the ") + what +
           " subscription: default = reliable, keep last 10 (matches reliable publishers only); sensor_data = "
           "best effort, keep last 5 (matches every publisher)");
}

// Rejects a topic that is not a valid ROS 2 name, at the key's line.
void check_topic(const std::string& key, const std::string& topic);

}  // namespace softservo::ros2

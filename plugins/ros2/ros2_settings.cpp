#include "ros2_settings.hpp"

#include "ros2_names.hpp"

#include <softservo/error.hpp>

namespace softservo::ros2 {

void check_topic(const std::string& key, const std::string& topic) {
  if (const std::string e = topic_name_error(topic); !e.empty()) throw ConfigError(key, e);
}

}  // namespace softservo::ros2

// What the `ros2` tests need around them: a DDS domain of their own on the
// loopback interface. TestDomain picks a domain id no other participant on
// this machine uses (other test programs, other people's runs), and sets,
// in this process's environment (so the children it starts inherit them):
//   ROS_DOMAIN_ID    that id
//   CYCLONEDDS_URI   the loopback interface only, multicast off, discovery by
//                    unicast to 127.0.0.1 (participant indices 0..29)
// ROS_LOCALHOST_ONLY is unset (the URI binds to loopback already).
// Child processes are tests/ros's ChildProcess: each in its own process
// group, stopped by its destructor, SIGTERM'd if the test dies.
#pragma once

#include "../ros/ros_harness.hpp"

#include <cstdint>
#include <string>

namespace softservo::ros2test {

using rostest::ChildProcess;
using rostest::now_s;
using rostest::read_text;

class TestDomain {
 public:
  TestDomain();
  ~TestDomain();
  std::uint32_t id() const { return id_; }
  const std::string& dir() const { return dir_; }  // temporary: logs, run outputs
  // A Fast DDS participant's view of the same network (the test's Fast DDS
  // peer reads it): the unicast discovery peer and the interface.
  static constexpr const char* kLoopback = "127.0.0.1";

 private:
  std::uint32_t id_ = 0;
  std::string dir_;
};

// The test program's domain, set up on first use.
TestDomain& domain();

}  // namespace softservo::ros2test

// The DDS side of a ROS 2 node on Eclipse Cyclone DDS's C API: the
// process's participant, ROS 2's QoS profiles, and a publication and a
// subscription of one topic with ROS 2's names (ros2_names.hpp).
//
// Participant: one per process (a ROS 2 context), shared by every ros2.*
// component, made on first use in the domain of ROS_DOMAIN_ID. Like
// rmw_cyclonedds_cpp it lets Cyclone read CYCLONEDDS_URI (network
// interfaces, discovery peers) and, with ROS_LOCALHOST_ONLY=1 (Humble),
// prepends a configuration that binds it to 127.0.0.1. Its USER_DATA is
// "enclave=/;", as an rmw_cyclonedds_cpp participant's. It lives until the
// process ends (Cyclone deletes it at exit).
//
// QoS (rmw/qos_profiles.h, mapped onto DDS as rmw_cyclonedds_cpp's
// create_readwrite_qos does):
//   Default     reliable, keep last 10, volatile   (rmw_qos_profile_default)
//   SensorData  best effort, keep last 5, volatile (rmw_qos_profile_sensor_data)
//   Latched     reliable, keep last 1, transient local (a ROS 1 latched topic)
// Every writer has autodispose off, as in rmw_cyclonedds_cpp.
//
// A subscription's callback runs on Cyclone's listener thread with each
// valid sample (loaned, valid during the call only); the destructor returns
// after any running callback has finished.
#pragma once

#include <dds/dds.h>

#include <cstdint>
#include <functional>
#include <string>

namespace softservo::ros2 {

enum class Qos { Default, SensorData, Latched };

// "default" or "sensor_data" (the values of the components' qos keys).
Qos qos_named(const std::string& name);

// The process's participant; Error naming `who` when it cannot be made
// (a bad ROS_DOMAIN_ID or CYCLONEDDS_URI).
dds_entity_t participant(const char* who);
// Its domain.
std::uint32_t participant_domain();

class Publication {
 public:
  // `topic` is the ROS 2 name ("/a/b"). Error naming `who` on failure.
  Publication(const dds_topic_descriptor_t* type, const std::string& topic, Qos qos, const char* who);
  ~Publication();
  Publication(const Publication&) = delete;
  Publication& operator=(const Publication&) = delete;

  // One sample of `type`; false when Cyclone refused it.
  bool write(const void* sample);
  // Matched subscriptions right now.
  std::uint32_t subscribers() const;
  // Until every matched reliable subscriber acknowledged what was written,
  // at most `seconds`.
  void wait_for_acks(double seconds);

 private:
  dds_entity_t topic_ = 0, writer_ = 0;
};

class Subscription {
 public:
  using Callback = std::function<void(const void* sample, const dds_sample_info_t& info)>;
  Subscription(const dds_topic_descriptor_t* type, const std::string& topic, Qos qos, Callback on_sample,
               const char* who);
  ~Subscription();
  Subscription(const Subscription&) = delete;
  Subscription& operator=(const Subscription&) = delete;

  // Matched publications right now.
  std::uint32_t publishers() const;

 private:
  static void on_data(dds_entity_t reader, void* self);
  Callback on_sample_;
  dds_entity_t topic_ = 0, reader_ = 0;
};

// A builtin_interfaces/Time of the wall clock (s since the epoch).
template <class Time>
void set_stamp(Time& t, double seconds) {
  const double whole = seconds < 0 ? 0 : static_cast<double>(static_cast<std::int64_t>(seconds));
  t.sec = static_cast<std::int32_t>(whole);
  t.nanosec = static_cast<std::uint32_t>((seconds - whole) * 1e9);
}

// A sequence field over memory the caller owns (Cyclone never frees it).
template <class Seq, class T>
void view(Seq& seq, T* data, std::size_t n) {
  seq._maximum = seq._length = static_cast<std::uint32_t>(n);
  seq._buffer = n ? data : nullptr;
  seq._release = false;
}

}  // namespace softservo::ros2

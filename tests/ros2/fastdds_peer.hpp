// A ROS 2 node as ROS 2's default middleware (rmw_fastrtps_cpp) would put
// it on the wire, written against eProsima Fast DDS 2.9 directly: its own
// participant, ROS 2's DDS names spelt out ("rt/..." topics, the types
// fastddsgen generated from plugins/ros2/idl, named "pkg::msg::dds_::T_"),
// and ROS 2's QoS profiles in Fast DDS's terms. Shares no code with
// plugins/ros2: what it sees and sends is only what crossed the wire.
//
// Bound to 127.0.0.1 (UDPv4 only, an interface whitelist, shared memory
// off) and discovering by unicast to 127.0.0.1, in the domain of
// ROS_DOMAIN_ID (dds_harness.hpp sets it).
#pragma once

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace softservo::fastddstest {

enum class Profile { Default, SensorData, Latched };  // rmw/qos_profiles.h, and a latched topic

class Peer {
 public:
  Peer();
  ~Peer();
  Peer(const Peer&) = delete;
  Peer& operator=(const Peer&) = delete;

  // (Each TypeSupport owns its fastddsgen PubSubType: pass
  // TypeSupport(new pkg::msg::dds_::T_PubSubType()).)
  // A writer of `type` on DDS topic `dds_topic` ("rt/...").
  eprosima::fastdds::dds::DataWriter* writer(eprosima::fastdds::dds::TypeSupport type, const std::string& dds_topic,
                                             Profile p);
  // A reader that hands every valid sample (as a void* to a sample of
  // `type`) to `on_sample`, on Fast DDS's listener thread.
  void reader(eprosima::fastdds::dds::TypeSupport type, const std::string& dds_topic, Profile p,
              std::function<void(const void*)> on_sample);
  std::uint32_t domain() const { return domain_; }

 private:
  struct Listener;
  eprosima::fastdds::dds::Topic* topic(eprosima::fastdds::dds::TypeSupport& type, const std::string& name);
  std::uint32_t domain_ = 0;
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  std::vector<std::unique_ptr<Listener>> listeners_;
  std::vector<eprosima::fastdds::dds::DataReader*> readers_;
  std::vector<eprosima::fastdds::dds::DataWriter*> writers_;
};

}  // namespace softservo::fastddstest

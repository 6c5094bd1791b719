#include "fastdds_peer.hpp"

#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>

#include <cstdlib>
#include <stdexcept>

namespace softservo::fastddstest {

using namespace eprosima::fastdds::dds;

namespace {

// As rmw_fastrtps_cpp maps a ROS 2 profile onto Fast DDS QoS.
template <class Qos>
void apply(Qos& q, Profile p) {
  switch (p) {
    case Profile::Default:
      q.reliability().kind = RELIABLE_RELIABILITY_QOS;
      q.history().kind = KEEP_LAST_HISTORY_QOS, q.history().depth = 10;
      q.durability().kind = VOLATILE_DURABILITY_QOS;
      break;
    case Profile::SensorData:
      q.reliability().kind = BEST_EFFORT_RELIABILITY_QOS;
      q.history().kind = KEEP_LAST_HISTORY_QOS, q.history().depth = 5;
      q.durability().kind = VOLATILE_DURABILITY_QOS;
      break;
    case Profile::Latched:
      q.reliability().kind = RELIABLE_RELIABILITY_QOS;
      q.history().kind = KEEP_LAST_HISTORY_QOS, q.history().depth = 1;
      q.durability().kind = TRANSIENT_LOCAL_DURABILITY_QOS;
      break;
  }
}

}  // namespace

struct Peer::Listener final : DataReaderListener {
  Listener(TypeSupport t, std::function<void(const void*)> f) : type(std::move(t)), on_sample(std::move(f)) {
    sample = type.create_data();
  }
  ~Listener() override { type.delete_data(sample); }
  void on_data_available(DataReader* reader) override {
    SampleInfo info;
    while (reader->take_next_sample(sample, &info) == ReturnCode_t::RETCODE_OK)
      if (info.valid_data) on_sample(sample);
  }
  TypeSupport type;
  std::function<void(const void*)> on_sample;
  void* sample = nullptr;
};

Peer::Peer() {
  const char* env = std::getenv("ROS_DOMAIN_ID");
  domain_ = env ? static_cast<std::uint32_t>(std::strtoul(env, nullptr, 10)) : 0;
  DomainParticipantQos pq = PARTICIPANT_QOS_DEFAULT;
  pq.name("softservo_fastdds_peer");
  pq.transport().use_builtin_transports = false;  // no shared memory: only what crosses UDP
  auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
  udp->interfaceWhiteList.push_back("127.0.0.1");
  udp->maxInitialPeersRange = 30;  // Cyclone's participants take indices 0..29 (dds_harness.hpp)
  pq.transport().user_transports.push_back(udp);
  eprosima::fastrtps::rtps::Locator_t peer;
  eprosima::fastrtps::rtps::IPLocator::setIPv4(peer, 127, 0, 0, 1);
  pq.wire_protocol().builtin.initialPeersList.push_back(peer);
  // No multicast discovery: the loopback interface carries unicast only here.
  eprosima::fastrtps::rtps::Locator_t meta;
  eprosima::fastrtps::rtps::IPLocator::setIPv4(meta, 127, 0, 0, 1);
  pq.wire_protocol().builtin.metatrafficUnicastLocatorList.push_back(meta);
  pq.wire_protocol().default_unicast_locator_list.push_back(meta);
  participant_ = DomainParticipantFactory::get_instance()->create_participant(domain_, pq);
  if (!participant_)
    throw std::runtime_error("Fast DDS: cannot create a participant in domain " + std::to_string(domain_));
  publisher_ = participant_->create_publisher(PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(SUBSCRIBER_QOS_DEFAULT);
}

Peer::~Peer() {
  for (auto* r : readers_) r->set_listener(nullptr);
  participant_->delete_contained_entities();
  DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

Topic* Peer::topic(TypeSupport& type, const std::string& name) {
  if (participant_->find_type(type.get_type_name()).empty()) type.register_type(participant_);
  if (TopicDescription* t = participant_->lookup_topicdescription(name)) return static_cast<Topic*>(t);
  return participant_->create_topic(name, type.get_type_name(), TOPIC_QOS_DEFAULT);
}

DataWriter* Peer::writer(TypeSupport type, const std::string& dds_topic, Profile p) {
  DataWriterQos q = DATAWRITER_QOS_DEFAULT;
  apply(q, p);
  DataWriter* w = publisher_->create_datawriter(topic(type, dds_topic), q);
  if (!w) throw std::runtime_error("Fast DDS: cannot write " + dds_topic);
  writers_.push_back(w);
  return w;
}

void Peer::reader(TypeSupport type, const std::string& dds_topic, Profile p,
                  std::function<void(const void*)> on_sample) {
  DataReaderQos q = DATAREADER_QOS_DEFAULT;
  apply(q, p);
  listeners_.push_back(std::make_unique<Listener>(type, std::move(on_sample)));
  DataReader* r = subscriber_->create_datareader(topic(type, dds_topic), q, listeners_.back().get());
  if (!r) throw std::runtime_error("Fast DDS: cannot read " + dds_topic);
  readers_.push_back(r);
}

}  // namespace softservo::fastddstest

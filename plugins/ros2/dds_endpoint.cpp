#include "dds_endpoint.hpp"

#include "ros2_names.hpp"

#include <softservo/error.hpp>

#include <cstdlib>
#include <memory>
#include <mutex>
#include <stdexcept>

namespace softservo::ros2 {

namespace {

std::mutex g_mutex;
dds_entity_t g_participant = 0;
std::uint32_t g_domain = 0;

struct QosDeleter {
  void operator()(dds_qos_t* q) const { dds_delete_qos(q); }
};
using QosPtr = std::unique_ptr<dds_qos_t, QosDeleter>;

QosPtr make_qos(Qos q) {
  QosPtr qos(dds_create_qos());
  dds_qset_writer_data_lifecycle(qos.get(), false);  // no autodispose, as rmw_cyclonedds_cpp
  dds_qset_liveliness(qos.get(), DDS_LIVELINESS_AUTOMATIC, DDS_INFINITY);
  switch (q) {
    case Qos::Default:
      dds_qset_history(qos.get(), DDS_HISTORY_KEEP_LAST, 10);
      dds_qset_reliability(qos.get(), DDS_RELIABILITY_RELIABLE, DDS_INFINITY);
      dds_qset_durability(qos.get(), DDS_DURABILITY_VOLATILE);
      break;
    case Qos::SensorData:
      dds_qset_history(qos.get(), DDS_HISTORY_KEEP_LAST, 5);
      dds_qset_reliability(qos.get(), DDS_RELIABILITY_BEST_EFFORT, 0);
      dds_qset_durability(qos.get(), DDS_DURABILITY_VOLATILE);
      break;
    case Qos::Latched:
      dds_qset_history(qos.get(), DDS_HISTORY_KEEP_LAST, 1);
      dds_qset_reliability(qos.get(), DDS_RELIABILITY_RELIABLE, DDS_INFINITY);
      dds_qset_durability(qos.get(), DDS_DURABILITY_TRANSIENT_LOCAL);
      // Cyclone keeps a transient-local writer's history by the durability
      // service QoS (rmw_cyclonedds_cpp sets it the same way).
      dds_qset_durability_service(qos.get(), 0, DDS_HISTORY_KEEP_LAST, 1, DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED,
                                  DDS_LENGTH_UNLIMITED);
      break;
  }
  return qos;
}

std::string why(const char* who, const std::string& what, dds_return_t rc) {
  return std::string(who) + ": " + what + ": " + dds_strretcode(rc);
}

dds_entity_t make_topic(const dds_topic_descriptor_t* type, const std::string& topic, const char* who) {
  if (const std::string e = topic_name_error(topic); !e.empty()) throw Error(std::string(who) + ": " + e);
  const dds_entity_t pp = participant(who);
  const std::string name = dds_topic(topic);
  const dds_entity_t t = dds_create_topic(pp, type, name.c_str(), nullptr, nullptr);
  if (t < 0) throw Error(why(who, "cannot create DDS topic " + name + " (" + type->m_typename + ")", t));
  return t;
}

}  // namespace

Qos qos_named(const std::string& name) { return name == "sensor_data" ? Qos::SensorData : Qos::Default; }

dds_entity_t participant(const char* who) {
  std::lock_guard<std::mutex> lock(g_mutex);
  if (g_participant > 0) return g_participant;
  std::uint32_t domain = 0;
  try {
    domain = ros_domain_id(std::getenv("ROS_DOMAIN_ID"));
  } catch (const std::invalid_argument& e) {
    throw Error(std::string(who) + ": " + e.what());
  }
  const char* localhost = std::getenv("ROS_LOCALHOST_ONLY");
  if (localhost && std::string(localhost) == "1") {
    // rmw_cyclonedds_cpp's localhost-only domain: the loopback interface,
    // then whatever CYCLONEDDS_URI adds (empty fragments are ignored).
    const char* uri = std::getenv("CYCLONEDDS_URI");
    const std::string config = std::string(
                                   "<CycloneDDS><Domain><General><Interfaces><NetworkInterface address=\"127.0.0.1\"/>"
                                   "</Interfaces></General></Domain></CycloneDDS>,") +
                               (uri ? uri : "");
    const dds_entity_t d = dds_create_domain(domain, config.c_str());
    if (d < 0 && d != DDS_RETCODE_PRECONDITION_NOT_MET)  // not met: the domain exists already
      throw Error(why(who, "cannot create the localhost-only DDS domain " + std::to_string(domain), d));
  }
  QosPtr qos(dds_create_qos());
  const std::string user_data = "enclave=/;";
  dds_qset_userdata(qos.get(), user_data.data(), user_data.size());
  const dds_entity_t pp = dds_create_participant(domain, qos.get(), nullptr);
  if (pp < 0)
    throw Error(why(who,
                    "cannot join DDS domain " + std::to_string(domain) +
                        " (ROS_DOMAIN_ID; is CYCLONEDDS_URI a valid configuration?)",
                    pp));
  g_participant = pp;
  g_domain = domain;
  return pp;
}

std::uint32_t participant_domain() {
  std::lock_guard<std::mutex> lock(g_mutex);
  return g_domain;
}

Publication::Publication(const dds_topic_descriptor_t* type, const std::string& topic, Qos qos, const char* who)
    : topic_(make_topic(type, topic, who)) {
  writer_ = dds_create_writer(participant(who), topic_, make_qos(qos).get(), nullptr);
  if (writer_ < 0) {
    const dds_return_t rc = writer_;
    dds_delete(topic_);
    throw Error(why(who, "cannot publish " + topic, rc));
  }
}

Publication::~Publication() {
  if (writer_ > 0) dds_delete(writer_);
  if (topic_ > 0) dds_delete(topic_);
}

bool Publication::write(const void* sample) { return dds_write(writer_, sample) == DDS_RETCODE_OK; }

std::uint32_t Publication::subscribers() const {
  dds_publication_matched_status_t st{};
  if (dds_get_publication_matched_status(writer_, &st) != DDS_RETCODE_OK) return 0;
  return st.current_count;
}

void Publication::wait_for_acks(double seconds) {
  dds_wait_for_acks(writer_, static_cast<dds_duration_t>(seconds * 1e9));
}

Subscription::Subscription(const dds_topic_descriptor_t* type, const std::string& topic, Qos qos, Callback on_sample,
                           const char* who)
    : on_sample_(std::move(on_sample)), topic_(make_topic(type, topic, who)) {
  dds_listener_t* listener = dds_create_listener(this);
  dds_lset_data_available(listener, &Subscription::on_data);
  reader_ = dds_create_reader(participant(who), topic_, make_qos(qos).get(), listener);
  dds_delete_listener(listener);
  if (reader_ < 0) {
    const dds_return_t rc = reader_;
    dds_delete(topic_);
    throw Error(why(who, "cannot subscribe to " + topic, rc));
  }
}

Subscription::~Subscription() {
  if (reader_ > 0) dds_delete(reader_);  // waits for a listener call in progress
  if (topic_ > 0) dds_delete(topic_);
}

std::uint32_t Subscription::publishers() const {
  dds_subscription_matched_status_t st{};
  if (dds_get_subscription_matched_status(reader_, &st) != DDS_RETCODE_OK) return 0;
  return st.current_count;
}

void Subscription::on_data(dds_entity_t reader, void* self) {
  auto* s = static_cast<Subscription*>(self);
  void* samples[4] = {nullptr, nullptr, nullptr, nullptr};
  dds_sample_info_t infos[4];
  for (;;) {
    const dds_return_t n = dds_take(reader, samples, infos, 4, 4);  // loaned
    if (n <= 0) return;
    for (dds_return_t i = 0; i < n; ++i)
      if (infos[i].valid_data) s->on_sample_(samples[i], infos[i]);
    dds_return_loan(reader, samples, n);
  }
}

}  // namespace softservo::ros2

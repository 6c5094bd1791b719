// The test program's own ROS 2 side on Cyclone DDS: a publisher repeating
// on its own thread, and a recorder of every sample a topic carries. Uses
// plugins/ros2's endpoints (the process's participant, in domain()).
#pragma once

#include "dds_endpoint.hpp"
#include "dds_harness.hpp"

#include <atomic>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace softservo::ros2test {

// Calls f at `hz` from its own thread until destroyed or paused.
class Repeater {
 public:
  Repeater(double hz, std::function<void()> f)
      : thread_([this, hz, f = std::move(f)] {
          while (!quit_) {
            if (!paused_) f();
            std::this_thread::sleep_for(std::chrono::duration<double>(1.0 / hz));
          }
        }) {}
  ~Repeater() {
    quit_ = true;
    thread_.join();
  }
  void pause() { paused_ = true; }

 private:
  std::atomic<bool> quit_{false}, paused_{false};
  std::thread thread_;
};

// Every sample of a topic, turned into T by `convert` on arrival, with its
// receive time.
template <class T>
class Recorder {
 public:
  struct Seen {
    double t;
    T v;
  };
  Recorder(const dds_topic_descriptor_t* type, const std::string& topic, softservo::ros2::Qos qos,
           std::function<T(const void*)> convert)
      : sub_(
            type, topic, qos,
            [this, convert](const void* sample, const dds_sample_info_t&) {
              T v = convert(sample);
              std::lock_guard<std::mutex> lock(mutex_);
              seen_.push_back({now_s(), std::move(v)});
            },
            "test") {}
  std::vector<Seen> seen() {
    std::lock_guard<std::mutex> lock(mutex_);
    return seen_;
  }
  std::uint32_t publishers() const { return sub_.publishers(); }
  template <class Pred>
  bool wait_for(double seconds, Pred pred) {
    const double end = now_s() + seconds;
    while (now_s() < end) {
      if (pred(seen())) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return pred(seen());
  }

 private:
  std::mutex mutex_;
  std::vector<Seen> seen_;
  softservo::ros2::Subscription sub_;
};

inline bool all_zero(const std::vector<double>& v) {
  for (double x : v)
    if (x != 0.0) return false;
  return true;
}

}  // namespace softservo::ros2test

// What the robot checks share: a driver started against the author's peer
// (Options::peer), calls watched against a deadline (a driver blocked on a
// dead peer must become a FAIL line, not a hung check), and the bounds a
// driver declares for them.
#pragma once

#include "kit.hpp"
#include "peer.hpp"

#include <chrono>
#include <functional>
#include <memory>
#include <string>

namespace softservo::conformance::detail {

// A driver under test with its peer. The robot goes before the peer.
struct RobotUnderTest {
  std::unique_ptr<Peer> peer;
  std::unique_ptr<Robot> robot;
  Robot* operator->() const { return robot.get(); }
  explicit operator bool() const { return robot != nullptr; }
  // Leaves both alive for good: one of the robot's calls is blocked in
  // plugin code on another thread, so neither may be destroyed under it
  // (the check's process ends right after its report).
  void abandon();
};

// Starts the peer (when the author gave one), builds the driver from `p`
// with Context::base_dir = the peer's directory, and, when `start`, calls
// start(). On failure the robot is null and `error` says why.
RobotUnderTest started(const ComponentInfo& info, const Params& p, const Options& opt, std::string& error,
                       bool start = true);

// Runs calls on one thread of its own (the same thread every time, as the
// host's control thread is) and waits for each at most a bound.
class WatchedCalls {
 public:
  WatchedCalls();
  ~WatchedCalls();  // joins the thread, or leaves it when a call is stuck
  WatchedCalls(const WatchedCalls&) = delete;
  WatchedCalls& operator=(const WatchedCalls&) = delete;
  // True when fn returned within `seconds` (an exception it threw is
  // rethrown here); false when it is still running: then every later run()
  // returns false at once.
  bool run(double seconds, const std::function<void()>& fn);
  // Waits up to `seconds` more for a call that is still running; true once
  // it has returned.
  bool wait(double seconds);
  bool stuck() const;

  struct State;

 private:
  std::shared_ptr<State> s_;
};

// The link timeout the driver declares: its parameter `read_timeout` or
// `timeout` (s, the configured value), else 1 s. `how` says which.
double declared_timeout(const ComponentInfo& info, const Params& p, std::string& how);
// A declaration's bound with the margin a loaded machine needs.
inline double with_margin(double timeout) { return 1.5 * timeout + 0.5; }
// Trait follow-tolerance=F (relative), else 0.2.
double follow_tolerance(const ComponentInfo& info);

// Seconds since `t0` on the steady clock.
double seconds_since(std::chrono::steady_clock::time_point t0);

}  // namespace softservo::conformance::detail

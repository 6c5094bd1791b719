// The author's peer of a robot driver (`conformance --peer "CMD ..."`): a
// fake robot or the bridge to a real one, started afresh for each robot
// check in a directory of its own, and played with by the checks — killed
// (a peer that dies), stopped (one that hangs) and continued.
//
// Ready: the peer's first line on stdout says it accepts connections. What
// it prints afterwards is kept: a peer that prints `command` for each
// motion command it receives and `stop` for each stop request lets the kit
// see what the driver sent (check quiet-after-stop); the reference peer
// `softservo-robot-server --report` does.
#pragma once

#include <softservo/process.hpp>

#include <memory>
#include <string>
#include <vector>

namespace softservo::conformance::detail {

class Peer {
 public:
  // Starts argv ({dir} replaced by the new directory) and waits for its
  // first line on stdout. Throws Error saying why it is not ready (not
  // found, exited, silent for ready_timeout s).
  static std::unique_ptr<Peer> start(const std::vector<std::string>& argv, double ready_timeout);
  ~Peer();  // continued if stopped, killed, its directory removed
  Peer(const Peer&) = delete;
  Peer& operator=(const Peer&) = delete;

  // The directory it runs for (also SOFTSERVO_PEER_DIR in its environment):
  // the driver's Context::base_dir.
  const std::string& dir() const { return dir_; }
  void kill();    // SIGKILL to its process group, waited for
  void freeze();  // SIGSTOP to its group: alive, connected, silent
  void thaw();    // SIGCONT
  // The lines it printed on stdout after its ready line, so far.
  std::vector<std::string> lines();
  // The last few hundred bytes of its stderr (for a message).
  std::string stderr_tail();

 private:
  Peer() = default;
  std::string dir_;
  std::unique_ptr<ChildProcess> child_;
  std::string out_;  // stdout after the ready line
  bool frozen_ = false;
};

}  // namespace softservo::conformance::detail

// `tcp_velocity`: a robot driven over TCP with the softservo robot protocol
// (docs/robot-protocol.md) — velocity commands out, positions in, as the
// paper's controller talked to its Stäubli arm. The reference peer is
// `softservo-robot-server`; a real robot needs a small bridge that speaks
// the same protocol.
//
// Safety behaviour:
//   * connect and every wait have timeouts (connect_timeout, read_timeout);
//   * a link that drops (EOF, reset, no STATE for read_timeout) is a fault
//     at the next command(): the run stops, the server's own disconnect rule
//     brings the arm to rest. There is no reconnection during a run — a
//     robot that vanished must not resume motion unattended. start() retries
//     the connection `connect_attempts` times, `retry_interval` apart;
//   * a watchdog thread sends STOP when command() has not been called for
//     watchdog_periods periods (a hung host), and heartbeats while idle; the
//     server runs the same watchdog on its side;
//   * non-finite or over-limit commands are refused here, and again by the
//     server; a STATE whose refused flag is set makes the next command() a
//     fault (the server stopped the arm: the host's command did not happen);
//   * every STATE is checked (dof finite values and integer flags): a
//     malformed one, an unexpected message type or bad framing is a link
//     fault, never a silent "alive";
//   * start()'s waits (server start, connect, retries, handshake) poll the
//     host's stop request (softservo/interrupt.hpp) and throw Interrupted.
//
// With spawn = true the driver starts its own server on 127.0.0.1 with an
// ephemeral port (tests, demos) and owns it; the fault `kill_robot_server`
// then kills that process.
//
// The driver is three parts: the server launcher (robot_server_launcher.hpp),
// the link — socket, handshake, framing, the newest STATE
// (robot_link.hpp) — and this class, which holds the policy: limits,
// retries, refusals, STOP and the watchdog.
#pragma once

#include "robot_link.hpp"
#include "robot_server_launcher.hpp"

#include <softservo/fault_target.hpp>
#include <softservo/process.hpp>
#include <softservo/robot.hpp>

#include <sys/types.h>

#include <atomic>
#include <chrono>
#include <optional>
#include <string>
#include <thread>

namespace softservo::robots {

class TcpVelocityRobot final : public Robot, public FaultTarget {
 public:
  explicit TcpVelocityRobot(const Context& ctx);
  ~TcpVelocityRobot() override;
  static std::vector<ParamSpec> params();

  int dof() const override { return dof_; }
  void start() override;
  void read(VectorRef x) override;
  Status command(VectorCRef u, double dt) override;
  Status stop() override;
  double max_velocity() const override { return max_velocity_; }

  std::vector<std::string> log_columns() const override { return {"ack_lag", "flags"}; }
  long watchdog_trips() const { return watchdog_trips_.load(); }
  void log_values(VectorRef out) const override;

  bool supports_fault(const char* name) const override;
  bool inject_fault(const char* name, double value) override;

 private:
  using Clock = std::chrono::steady_clock;
  void spawn_server();
  void connect_with_retries();
  void watchdog_loop();
  void close_all();

  // Parameters.
  RobotEndpoint endpoint_;  // the port of a spawned server is known after spawn_server()
  int dof_;
  bool spawn_;
  std::string server_path_, base_dir_;
  Logger log_;  // says why a connection attempt failed while start() retries
  double period_, connect_timeout_, read_timeout_, retry_interval_;
  int connect_attempts_, watchdog_periods_;
  double max_velocity_;
  Doubles server_args_;

  // The link is the control thread's; the watchdog thread sends through
  // it too (RobotLink::send is thread-safe). Built in the constructor.
  std::optional<RobotLink> link_;
  std::optional<ChildProcess> server_;  // the spawned server (spawn = true)
  std::atomic<long> watchdog_trips_{0};
  std::atomic<long long> last_command_ns_{0};
  std::atomic<bool> quit_{false}, commanding_{false};
  std::thread watchdog_;
};

}  // namespace softservo::robots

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
#pragma once

#include <softservo/robot_protocol.hpp>

#include <softservo/fault_target.hpp>
#include <softservo/process.hpp>
#include <softservo/robot.hpp>

#include <sys/types.h>

#include <atomic>
#include <chrono>
#include <mutex>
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
  bool connect_once(std::string& why);
  std::string where() const;  // "HOST:PORT" or the socket's path, for messages
  void handshake();
  // Drains the socket (non-blocking) and keeps the newest state. Returns
  // false when the link is down (down_why_ set).
  bool poll_socket();
  // Both threads send (the watchdog its STOPs and heartbeats), one message
  // at a time under send_mutex_. `stop_ordinal`: for a STOP, which one it
  // is (1, 2, ...): one STOPPED answers each STOP, in order.
  bool send(robot_protocol::MsgType type, const double* v, int n, long* stop_ordinal = nullptr);
  // `err`: the errno of the system call that failed, 0 when none did (a
  // protocol fault or a timeout must not carry a stale errno in its text).
  void link_down(const char* why, int err = 0);
  void watchdog_loop();
  void close_all();

  // Parameters.
  std::string host_;
  int port_;
  std::string socket_;  // a UNIX socket instead of host:port
  int dof_;
  bool spawn_;
  std::string server_path_, base_dir_;
  Logger log_;  // says why a connection attempt failed while start() retries
  double period_, connect_timeout_, read_timeout_, retry_interval_;
  int connect_attempts_, watchdog_periods_;
  double max_velocity_;
  Doubles server_args_;

  // Link state. The socket is written by the control thread and the
  // watchdog thread, hence the mutex (never contended in steady state);
  // everything else is the control thread's, but for the atomics.
  int fd_ = -1;
  std::optional<ChildProcess> server_;  // the spawned server (spawn = true)
  std::mutex send_mutex_;
  robot_protocol::Decoder decoder_;
  robot_protocol::Message msg_;
  std::uint32_t seq_ = 0, last_cmd_seq_ = 0, acked_ = 0;  // seq_: under send_mutex_
  // The newest STATE's seq, acknowledged by every message sent: the control
  // thread reads STATEs, both threads send. Nothing else rides on it.
  std::atomic<std::uint32_t> last_state_seq_{0};
  Vector x_;
  std::uint32_t flags_ = 0;
  long stops_sent_ = 0;       // under send_mutex_ (the watchdog sends STOPs too)
  long stops_confirmed_ = 0;  // STOPPEDs read (control thread)
  std::atomic<long> watchdog_trips_{0};
  bool refused_ = false;  // a STATE said the server refused a VELOCITY: the next command() is a fault
  bool down_ = false;
  const char* down_why_ = "";  // static strings only: no allocation on the loop path
  int down_errno_ = 0;
  Clock::time_point last_state_;
  std::atomic<long long> last_command_ns_{0};
  std::atomic<bool> quit_{false}, commanding_{false};
  std::thread watchdog_;
};

}  // namespace softservo::robots

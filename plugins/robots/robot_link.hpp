// One connection to a robot server in the softservo robot protocol
// (docs/robot-protocol.md), as tcp_velocity's driver uses it: connect over
// TCP or a UNIX socket, the HELLO/WELCOME handshake, then on the loop path
// send messages and drain the socket for the newest STATE.
//
// A link that drops (EOF, reset, bad framing, a malformed STATE, an
// unexpected message, no STATE for read_timeout) is marked down once and
// stays down: there is no reconnection during a run.
//
// Threads: send() may be called from any thread (the driver's watchdog
// sends STOPs and heartbeats), one message at a time; everything else is the
// control thread's.
#pragma once

#include <softservo/robot_protocol.hpp>
#include <softservo/types.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <mutex>
#include <string>

namespace softservo::robots {

// Where the server is: a UNIX socket's path, or else an IPv4 host and port.
struct RobotEndpoint {
  std::string host;
  int port = 0;
  std::string socket;
  // "HOST:PORT" or the socket's path, for messages.
  std::string describe() const;
};

struct RobotLinkTiming {
  double period = 0.0;           // the control period: the send timeout is one period (at least 1 ms)
  double connect_timeout = 0.0;  // per connection attempt and for the handshake
  double read_timeout = 0.0;     // no STATE for this long: the link is down
};

class RobotLink {
 public:
  RobotLink(int dof, RobotLinkTiming timing);
  ~RobotLink();
  RobotLink(const RobotLink&) = delete;
  RobotLink& operator=(const RobotLink&) = delete;

  // One attempt; false with `why` set when it failed. Throws Interrupted
  // when the host asks to stop while it waits.
  bool connect(const RobotEndpoint& endpoint, std::string& why);
  // HELLO with the period and watchdog, then the server's WELCOME: its DOF
  // must be ours. Returns the server's velocity limit; the WELCOME's
  // positions become position(). Throws Error (or Interrupted).
  double handshake(int watchdog_periods, const std::string& where);
  void close();
  bool connected() const { return fd_ >= 0; }

  // [loop] Both threads send, one message at a time. `stop_ordinal`: for a
  // STOP, which one it is (1, 2, ...): one STOPPED answers each STOP, in
  // order.
  bool send(robot_protocol::MsgType type, const double* v, int n, long* stop_ordinal = nullptr);
  // [loop] Drains the socket (non-blocking) and keeps the newest state.
  // False when the link is down.
  bool poll();
  // [loop] Waits up to `ms` for the socket to become readable.
  void wait_readable(int ms) const;
  // [loop] Marks the link down; the first reason is kept. `err`: the errno
  // of the system call that failed, 0 when none did (a protocol fault or a
  // timeout must not carry a stale errno in its text). `why`: a static
  // string (no allocation on the loop path).
  void mark_down(const char* why, int err = 0);

  bool down() const { return down_; }
  const char* down_why() const { return down_why_; }
  int down_errno() const { return down_errno_; }
  // The newest STATE's positions and flags.
  const Vector& position() const { return x_; }
  std::uint32_t flags() const { return flags_; }
  // A STATE said the server refused a VELOCITY (sticky).
  bool refused() const { return refused_; }
  long stops_confirmed() const { return stops_confirmed_; }
  // VELOCITY messages sent that no STATE has acknowledged yet.
  double ack_lag() const { return static_cast<double>(last_cmd_seq_ - std::min(acked_, last_cmd_seq_)); }

 private:
  using Clock = std::chrono::steady_clock;
  // False when the socket reported an error, EOF or a protocol fault.
  bool read_messages();
  bool take_state();

  int dof_;
  RobotLinkTiming timing_;
  bool unix_ = false;
  // The socket is written by the control thread and the watchdog thread,
  // hence the mutex (never contended in steady state); everything else is
  // the control thread's, but for the atomic.
  int fd_ = -1;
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
  bool refused_ = false;
  bool down_ = false;
  const char* down_why_ = "";
  int down_errno_ = 0;
  Clock::time_point last_state_;
};

}  // namespace softservo::robots

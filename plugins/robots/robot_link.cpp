#include "robot_link.hpp"

#include "interruptible_wait.hpp"

#include <softservo/error.hpp>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

namespace softservo::robots {

namespace rp = robot_protocol;

std::string RobotEndpoint::describe() const { return socket.empty() ? host + ":" + std::to_string(port) : socket; }

RobotLink::RobotLink(int dof, RobotLinkTiming timing) : dof_(dof), timing_(timing), x_(Vector::Zero(dof)) {}

RobotLink::~RobotLink() { close(); }

void RobotLink::close() {
  std::lock_guard<std::mutex> lock(send_mutex_);
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

// ---- start: connect and handshake (may throw) ----

bool RobotLink::connect(const RobotEndpoint& endpoint, std::string& why) {
  unix_ = !endpoint.socket.empty();
  const int fd = ::socket(unix_ ? AF_UNIX : AF_INET, SOCK_STREAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
  if (fd < 0) {
    why = std::strerror(errno);
    return false;
  }
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<std::uint16_t>(endpoint.port));
  inet_pton(AF_INET, endpoint.host.c_str(), &addr.sin_addr);
  sockaddr_un local{};
  local.sun_family = AF_UNIX;
  std::memcpy(local.sun_path, endpoint.socket.c_str(), std::min(endpoint.socket.size() + 1, sizeof local.sun_path));
  int rc = unix_ ? ::connect(fd, reinterpret_cast<sockaddr*>(&local), sizeof local)
                 : ::connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr);
  if (rc != 0 && errno == EINPROGRESS) {
    // Waited in 20 ms slices: connect_timeout may be a minute, Ctrl-C must
    // be obeyed at once.
    const auto deadline = Clock::now() + std::chrono::duration<double>(timing_.connect_timeout);
    rc = 0;
    while (rc == 0 && Clock::now() < deadline) {
      if (stop_requested()) {
        ::close(fd);
        detail::throw_if_stop_requested("connecting");
      }
      pollfd p{fd, POLLOUT, 0};
      rc = ::poll(&p, 1, 20);
      if (rc < 0 && errno == EINTR) rc = 0;
    }
    if (rc == 0) {
      ::close(fd);
      why = "connect timed out";
      return false;
    }
    int so = 0;
    socklen_t len = sizeof so;
    getsockopt(fd, SOL_SOCKET, SO_ERROR, &so, &len);
    rc = so == 0 ? 0 : -1;
    errno = so;
  }
  if (rc != 0) {
    why = std::strerror(errno);
    ::close(fd);
    return false;
  }
  int one = 1;
  if (!unix_) setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
  fd_ = fd;
  return true;
}

double RobotLink::handshake(int watchdog_periods, const std::string& where) {
  const double hello[3] = {timing_.period, static_cast<double>(watchdog_periods), static_cast<double>(dof_)};
  if (!send(rp::MsgType::Hello, hello, 3))
    throw Error(std::string("tcp_velocity: HELLO not sent: ") + std::strerror(errno));
  const auto deadline = Clock::now() + std::chrono::duration<double>(timing_.connect_timeout);
  while (Clock::now() < deadline) {
    detail::throw_if_stop_requested("waiting for the handshake");
    wait_readable(20);
    const ssize_t k = rp::receive_available(fd_, decoder_);
    if (k == 0 || k == -1) throw Error("tcp_velocity: the server closed the connection during the handshake");
    const rp::Decoder::Result r = decoder_.next(msg_);
    if (r == rp::Decoder::Result::Bad || r == rp::Decoder::Result::TooLong)
      throw Error("tcp_velocity: bad framing from the server during the handshake");
    if (r != rp::Decoder::Result::Message) continue;
    if (msg_.type() == rp::MsgType::Error) {
      const double code = msg_.h.count >= 1 ? msg_.v[0] : -1.0;
      const bool known = rp::is_integer_in(code, 0, 1e6);
      throw Error("tcp_velocity: the server refused the handshake (error " +
                  (known ? std::to_string(static_cast<int>(code)) : std::string("?")) +
                  (known && static_cast<int>(code) == rp::kBadDof ? ": dof mismatch" : "") + ")");
    }
    if (msg_.type() == rp::MsgType::Welcome && msg_.h.count >= 1 && rp::is_integer_in(msg_.v[0], 1, rp::kMaxDof) &&
        static_cast<int>(msg_.v[0]) != dof_)
      throw Error("tcp_velocity: the server has " + std::to_string(static_cast<int>(msg_.v[0])) +
                  " DOF, the config says " + std::to_string(dof_));
    if (const char* bad = rp::check_welcome(msg_, dof_)) throw Error(std::string("tcp_velocity: ") + bad);
    for (int i = 0; i < dof_; ++i) x_(i) = msg_.v[3 + static_cast<std::size_t>(i)];
    last_state_ = Clock::now();
    return msg_.v[1];
  }
  throw Error("tcp_velocity: no WELCOME from " + where + " within connect_timeout");
}

// ---- the loop path: no allocation, no throw ----

bool RobotLink::send(rp::MsgType type, const double* v, int n, long* stop_ordinal) {
  std::lock_guard<std::mutex> lock(send_mutex_);
  if (fd_ < 0) return false;
  rp::Message m;
  m.h.type = static_cast<std::uint16_t>(type);
  m.h.count = static_cast<std::uint16_t>(n);
  m.h.seq = ++seq_;
  m.h.ack = last_state_seq_.load(std::memory_order_relaxed);
  for (int i = 0; i < n; ++i) m.v[static_cast<std::size_t>(i)] = v[i];
  if (type == rp::MsgType::Velocity) last_cmd_seq_ = m.h.seq;
  if (type == rp::MsgType::Stop) {
    ++stops_sent_;
    if (stop_ordinal) *stop_ordinal = stops_sent_;
  }
  return rp::send_message(fd_, m, static_cast<int>(std::max(1.0, 1000 * timing_.period)));
}

void RobotLink::wait_readable(int ms) const {
  pollfd p{fd_, POLLIN, 0};
  ::poll(&p, 1, ms);
}

void RobotLink::mark_down(const char* why, int err) {
  if (down_) return;
  down_ = true;
  down_why_ = why;
  down_errno_ = err;
}

bool RobotLink::take_state() {
  // Only a complete, sane STATE counts as a sign of life: one without
  // values would keep the link "alive" while x never updates.
  std::uint32_t flags = 0;
  if (const char* bad = rp::check_state(msg_, dof_, flags)) {
    mark_down(bad);
    return false;
  }
  for (int i = 0; i < dof_; ++i) x_(i) = msg_.v[static_cast<std::size_t>(i)];
  flags_ = flags;
  if (flags & rp::kRefused) refused_ = true;  // sticky: every later command() reports it
  acked_ = msg_.h.ack;
  last_state_seq_.store(msg_.h.seq, std::memory_order_relaxed);
  last_state_ = Clock::now();
  if (msg_.type() == rp::MsgType::Stopped) ++stops_confirmed_;
  return true;
}

bool RobotLink::read_messages() {
  for (;;) {
    const ssize_t k = rp::receive_available(fd_, decoder_);
    if (k == -2) return true;
    if (k == 0) {
      mark_down("the server closed the connection");
      return false;
    }
    if (k < 0) {
      const int err = errno;
      mark_down(err == ECONNRESET || err == EPIPE ? "the server reset the connection" : "socket error", err);
      return false;
    }
    rp::Decoder::Result r;
    while ((r = decoder_.next(msg_)) == rp::Decoder::Result::Message) {
      switch (msg_.type()) {
        case rp::MsgType::State:
        case rp::MsgType::Stopped:
          if (!take_state()) return false;
          break;
        case rp::MsgType::Error:
          mark_down("the server sent ERROR and closed the connection");
          return false;
        default:  // HELLO, WELCOME again, VELOCITY, ...: the peer does not speak the protocol
          mark_down("unexpected message type from the server");
          return false;
      }
    }
    if (r == rp::Decoder::Result::Bad || r == rp::Decoder::Result::TooLong) {
      mark_down(r == rp::Decoder::Result::Bad ? "bad framing from the server"
                                              : "message longer than 64 values from the server");
      return false;
    }
  }
}

bool RobotLink::poll() {
  if (down_) return false;
  if (!read_messages()) return false;
  if (Clock::now() - last_state_ > std::chrono::duration<double>(timing_.read_timeout)) {
    mark_down("no STATE within read_timeout");
    return false;
  }
  return true;
}

}  // namespace softservo::robots

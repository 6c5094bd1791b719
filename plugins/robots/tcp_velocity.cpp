#include "tcp_velocity.hpp"

#include <softservo/settings.hpp>

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <softservo/interrupt.hpp>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>

namespace softservo::robots {

namespace rp = robot_protocol;
namespace fs = std::filesystem;

namespace {

// How long a spawned server may take to end after SIGTERM before SIGKILL.
constexpr double kServerGraceS = 1.0;

struct TcpVelocitySettings {
  std::string host;
  int port;
  int dof;
  bool spawn;
  std::string server_path;
  Doubles server_args;
  double connect_timeout;
  double read_timeout;
  std::string socket;
  int connect_attempts;
  double retry_interval;
  int watchdog_periods;
  double max_velocity;

  static const SettingsSpec<TcpVelocitySettings>& spec() {
    using S = TcpVelocitySettings;
    static const auto spec = [] {
      SettingsSpec<S> s;
      s.field("host", &S::host)
          .def("127.0.0.1")
          .doc("IPv4 address of the robot server; loopback unless another address is given explicitly");
      s.field("port", &S::port)
          .def(std::int64_t{rp::kDefaultPort})
          .range(0, 65535)
          .doc("TCP port of the robot server (ignored with spawn = true: the spawned server picks a free one)");
      s.field("socket", &S::socket)
          .def("")
          .doc(
              "a UNIX socket of the robot server instead of host:port (relative: to the pipeline's directory), "
              "e.g. a bridge on this machine");
      s.field("dof", &S::dof)
          .def(std::int64_t{2})
          .range(1, 32)
          .doc("task coordinates of the robot (checked against the server)");
      s.field("spawn", &S::spawn)
          .def(false)
          .doc("start a softservo-robot-server on 127.0.0.1 for this run, and stop it afterwards");
      s.field("server_path", &S::server_path)
          .def("")
          .doc("spawn: the server program (default: softservo-robot-server beside the host program, then PATH)");
      s.field("server_args", &S::server_args)
          .def(Doubles{})
          .at_least(0.0)
          .doc("spawn: --max-velocity, --max-acceleration, --limit of the spawned server (0 = none), in that order");
      s.field("connect_timeout", &S::connect_timeout)
          .def(2.0)
          .range_open_closed(0.0, 60.0)
          .unit("s")
          .doc("longest wait for the connection and the handshake (per attempt)");
      s.field("read_timeout", &S::read_timeout)
          .def(0.05)
          .range_open_closed(0.0, 10.0)
          .unit("s")
          .doc("a link that sends no STATE for this long is down (fault)");
      s.field("connect_attempts", &S::connect_attempts)
          .def(std::int64_t{3})
          .range(1, 100)
          .doc("connection attempts at start(); during a run a lost link is a fault, never reconnected");
      s.field("retry_interval", &S::retry_interval)
          .def(0.2)
          .range(0.0, 10.0)
          .unit("s")
          .doc("pause between connection attempts");
      s.field("watchdog_periods", &S::watchdog_periods)
          .def(std::int64_t{5})
          .range(1, 1000)
          .doc("no command for this many periods: the driver sends STOP (the server applies the same rule)");
      s.field("max_velocity", &S::max_velocity)
          .def(std::numeric_limits<double>::infinity())
          .above(0.0)
          .unit("x units/s")
          .doc("largest |u_i| sent; larger commands are refused (the server's own limit also applies)");
      return s;
    }();
    return spec;
  }
};

// Every value passed to the spawned server keeps all its digits
// (std::to_string's six decimals turned a limit of 1e-7 into 0).
std::string exact(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

// The host asked to stop (Ctrl-C) while start() waits: give up at once.
void throw_if_stop_requested(const char* during) {
  if (stop_requested()) throw Interrupted(std::string("tcp_velocity: interrupted while ") + during);
}

// Sleeps `seconds` in slices of at most 20 ms, giving up when the host asks to stop.
void interruptible_sleep(double seconds, const char* during) {
  const auto start = std::chrono::steady_clock::now();
  for (;;) {
    throw_if_stop_requested(during);
    const double left = seconds - std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (left <= 0) return;
    std::this_thread::sleep_for(std::chrono::duration<double>(std::min(left, 0.02)));
  }
}

}  // namespace

std::vector<ParamSpec> TcpVelocityRobot::params() { return TcpVelocitySettings::spec().params(); }

TcpVelocityRobot::TcpVelocityRobot(const Context& ctx) : base_dir_(ctx.base_dir), log_(ctx.log), period_(ctx.period) {
  const auto conf = ctx.params.as<TcpVelocitySettings>();
  host_ = conf.host;
  port_ = conf.port;
  if (!conf.socket.empty())
    socket_ = std::filesystem::path(conf.socket).is_absolute()
                  ? conf.socket
                  : (std::filesystem::path(ctx.base_dir) / conf.socket).string();
  if (socket_.size() >= sizeof(sockaddr_un{}.sun_path)) throw ConfigError("socket", "path too long for a UNIX socket");
  if (!socket_.empty() && conf.spawn)
    throw ConfigError("socket", "not with spawn = true (the spawned server is on TCP)");
  dof_ = conf.dof;
  spawn_ = conf.spawn;
  server_path_ = conf.server_path;
  connect_timeout_ = conf.connect_timeout;
  read_timeout_ = conf.read_timeout;
  retry_interval_ = conf.retry_interval;
  connect_attempts_ = conf.connect_attempts;
  watchdog_periods_ = conf.watchdog_periods;
  max_velocity_ = conf.max_velocity;
  x_ = Vector::Zero(dof_);
  in_addr a{};
  if (inet_pton(AF_INET, host_.c_str(), &a) != 1)
    throw ConfigError("host", "must be an IPv4 address, got '" + host_ + "'");
  if (spawn_) host_ = "127.0.0.1";  // a spawned server is always local
  if (!spawn_ && socket_.empty() && port_ == 0) throw ConfigError("port", "port 0 only makes sense with spawn = true");
  const Doubles args = conf.server_args;
  if (args.size() > 3) throw ConfigError("server_args", "at most 3 values: max velocity, max acceleration, limit");
  server_args_ = args;
}

TcpVelocityRobot::~TcpVelocityRobot() { close_all(); }

void TcpVelocityRobot::close_all() {
  quit_.store(true);
  if (watchdog_.joinable()) watchdog_.join();
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  if (server_) {
    server_->terminate(kServerGraceS);
    server_.reset();
  }
}

// ---- start: spawn, connect, handshake (may throw) ----

void TcpVelocityRobot::spawn_server() {
  std::string path = server_path_;
  if (!path.empty() && fs::path(path).is_relative() && fs::exists(fs::path(base_dir_) / path))
    path = (fs::path(base_dir_) / path).string();
  if (path.empty()) {
    std::error_code ec;
    const fs::path exe_dir = fs::read_symlink("/proc/self/exe", ec).parent_path();
    for (const fs::path& candidate : {exe_dir / "softservo-robot-server", exe_dir / ".." / "softservo-robot-server"})
      if (!ec && fs::exists(candidate)) {
        path = candidate.string();
        break;
      }
    if (path.empty()) path = "softservo-robot-server";  // PATH
  }
  std::vector<std::string> args{path,
                                "--host",
                                "127.0.0.1",
                                "--port",
                                "0",
                                "--dof",
                                std::to_string(dof_),
                                "--period",
                                exact(period_),
                                "--once",
                                "--timeout",
                                exact(std::max(1.0, 50 * period_)),
                                "--handshake-timeout",
                                exact(connect_timeout_)};
  const char* names[] = {"--max-velocity", "--max-acceleration", "--limit"};
  for (std::size_t i = 0; i < server_args_.size(); ++i)
    if (server_args_[i] > 0) {
      args.push_back(names[i]);
      args.push_back(exact(server_args_[i]));
    }
  // Its own process group: a Ctrl-C at the terminal reaches the host, which
  // stops the arm through the driver before it ends the server.
  ChildOptions o;
  o.out = ChildStream::capture;
  o.capture_limit = 4096;
  try {
    server_ = ChildProcess::spawn(args, o);
  } catch (const Error& e) {
    throw Error(std::string("tcp_velocity: ") + e.what());
  }
  // The server prints "...: listening on 127.0.0.1:PORT" when it accepts.
  const auto deadline = Clock::now() + std::chrono::duration<double>(connect_timeout_);
  bool ended = false;
  while (server_->out().find('\n') == std::string::npos && Clock::now() < deadline && !ended) {
    throw_if_stop_requested("starting the robot server");
    ended = server_->poll(0.05);
  }
  const std::string line = server_->out();
  // Its one line read, the pipe is closed: nobody would drain it during the
  // run (the server writes nothing else to stdout; its messages go to
  // stderr, the host's).
  server_->close_pipes();
  const auto colon = line.rfind(':');
  if (line.find("listening on") == std::string::npos || colon == std::string::npos) {
    const std::string why = server_->finished() ? " (it ended: " + server_->exit().describe() + ")" : "";
    throw Error("tcp_velocity: " + path + " did not report its port within connect_timeout" + why);
  }
  port_ = std::atoi(line.c_str() + colon + 1);
}

std::string TcpVelocityRobot::where() const { return socket_.empty() ? host_ + ":" + std::to_string(port_) : socket_; }

bool TcpVelocityRobot::connect_once(std::string& why) {
  const int fd = ::socket(socket_.empty() ? AF_INET : AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
  if (fd < 0) {
    why = std::strerror(errno);
    return false;
  }
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<std::uint16_t>(port_));
  inet_pton(AF_INET, host_.c_str(), &addr.sin_addr);
  sockaddr_un local{};
  local.sun_family = AF_UNIX;
  std::memcpy(local.sun_path, socket_.c_str(), socket_.size() + 1);
  int rc = socket_.empty() ? ::connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr)
                           : ::connect(fd, reinterpret_cast<sockaddr*>(&local), sizeof local);
  if (rc != 0 && errno == EINPROGRESS) {
    // Waited in 20 ms slices: connect_timeout may be a minute, Ctrl-C must
    // be obeyed at once.
    const auto deadline = Clock::now() + std::chrono::duration<double>(connect_timeout_);
    rc = 0;
    while (rc == 0 && Clock::now() < deadline) {
      if (stop_requested()) {
        ::close(fd);
        throw_if_stop_requested("connecting");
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
  if (socket_.empty()) setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
  fd_ = fd;
  return true;
}

void TcpVelocityRobot::connect_with_retries() {
  std::string why;
  for (int attempt = 1; attempt <= connect_attempts_; ++attempt) {
    throw_if_stop_requested("connecting");
    if (connect_once(why)) return;
    if (attempt < connect_attempts_) {
      // An integrator watching start() wait sees why, not a silent pause.
      log_.info("cannot connect to %s:%d (attempt %d of %d): %s; retrying in %.3g s", host_.c_str(), port_, attempt,
                connect_attempts_, why.c_str(), retry_interval_);
      interruptible_sleep(retry_interval_, "waiting to retry the connection");
    }
  }
  throw Error("tcp_velocity: cannot connect to " + where() + " after " + std::to_string(connect_attempts_) +
              " attempt(s): " + why);
}

void TcpVelocityRobot::handshake() {
  const double hello[3] = {period_, static_cast<double>(watchdog_periods_), static_cast<double>(dof_)};
  if (!send(rp::MsgType::Hello, hello, 3))
    throw Error(std::string("tcp_velocity: HELLO not sent: ") + std::strerror(errno));
  const auto deadline = Clock::now() + std::chrono::duration<double>(connect_timeout_);
  while (Clock::now() < deadline) {
    throw_if_stop_requested("waiting for the handshake");
    pollfd p{fd_, POLLIN, 0};
    ::poll(&p, 1, 20);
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
    max_velocity_ = std::min(max_velocity_, msg_.v[1]);
    for (int i = 0; i < dof_; ++i) x_(i) = msg_.v[3 + static_cast<std::size_t>(i)];
    last_state_ = Clock::now();
    return;
  }
  throw Error("tcp_velocity: no WELCOME from " + where() + " within connect_timeout");
}

void TcpVelocityRobot::start() {
  if (spawn_) spawn_server();
  connect_with_retries();
  handshake();
  last_command_ns_.store(Clock::now().time_since_epoch().count());
  watchdog_ = std::thread([this] { watchdog_loop(); });
}

// ---- the loop path: no allocation, no throw ----

bool TcpVelocityRobot::send(rp::MsgType type, const double* v, int n, long* stop_ordinal) {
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
  return rp::send_message(fd_, m, static_cast<int>(std::max(1.0, 1000 * period_)));
}

void TcpVelocityRobot::link_down(const char* why, int err) {
  if (down_) return;
  down_ = true;
  down_why_ = why;
  down_errno_ = err;
}

bool TcpVelocityRobot::poll_socket() {
  if (down_) return false;
  for (;;) {
    const ssize_t k = rp::receive_available(fd_, decoder_);
    if (k == -2) break;
    if (k == 0) {
      link_down("the server closed the connection");
      return false;
    }
    if (k < 0) {
      const int err = errno;
      link_down(err == ECONNRESET || err == EPIPE ? "the server reset the connection" : "socket error", err);
      return false;
    }
    rp::Decoder::Result r;
    while ((r = decoder_.next(msg_)) == rp::Decoder::Result::Message) {
      switch (msg_.type()) {
        case rp::MsgType::State:
        case rp::MsgType::Stopped: {
          // Only a complete, sane STATE counts as a sign of life: one without
          // values would keep the link "alive" while x never updates.
          std::uint32_t flags = 0;
          if (const char* bad = rp::check_state(msg_, dof_, flags)) {
            link_down(bad);
            return false;
          }
          for (int i = 0; i < dof_; ++i) x_(i) = msg_.v[static_cast<std::size_t>(i)];
          flags_ = flags;
          if (flags & rp::kRefused) refused_ = true;  // sticky until command() reports it
          acked_ = msg_.h.ack;
          last_state_seq_.store(msg_.h.seq, std::memory_order_relaxed);
          last_state_ = Clock::now();
          if (msg_.type() == rp::MsgType::Stopped) ++stops_confirmed_;
          break;
        }
        case rp::MsgType::Error:
          link_down("the server sent ERROR and closed the connection");
          return false;
        default:  // HELLO, WELCOME again, VELOCITY, ...: the peer does not speak the protocol
          link_down("unexpected message type from the server");
          return false;
      }
    }
    if (r == rp::Decoder::Result::Bad || r == rp::Decoder::Result::TooLong) {
      link_down(r == rp::Decoder::Result::Bad ? "bad framing from the server"
                                              : "message longer than 64 values from the server");
      return false;
    }
  }
  if (Clock::now() - last_state_ > std::chrono::duration<double>(read_timeout_)) {
    link_down("no STATE within read_timeout");
    return false;
  }
  return true;
}

void TcpVelocityRobot::read(VectorRef x) {
  poll_socket();
  x = x_;
}

Status TcpVelocityRobot::command(VectorCRef u, double /*dt*/) {
  commanding_.store(true);
  last_command_ns_.store(Clock::now().time_since_epoch().count());
  if (!poll_socket())
    return Status::fault(std::string("link down: ") + down_why_ +
                         (down_errno_ ? std::string(" (") + std::strerror(down_errno_) + ")" : ""));
  if (refused_) {
    // The server refused an earlier VELOCITY and stopped the arm: the motion
    // the host believes in did not happen. Never carry on as if it had.
    send(rp::MsgType::Stop, nullptr, 0);
    commanding_.store(false);
    return Status::fault("the server refused a velocity command (refused flag in STATE); STOP sent");
  }
  // Exactly: the safety layer clamps to the limit, so a value even one ulp
  // above it is a defect upstream, and the server would refuse it.
  if (u.size() != dof_ || !u.allFinite() || u.cwiseAbs().maxCoeff() > max_velocity_) {
    send(rp::MsgType::Stop, nullptr, 0);
    commanding_.store(false);
    return Status::fault(u.size() != dof_ ? "command has the wrong size"
                         : !u.allFinite() ? "non-finite velocity command refused (STOP sent)"
                                          : "velocity command above max_velocity refused (STOP sent)");
  }
  if (!send(rp::MsgType::Velocity, u.data(), dof_)) {
    const int err = errno;
    link_down("send failed", err);
    return Status::fault(std::string("link down: send failed (") + std::strerror(err) + ")");
  }
  return Status::ok();
}

Status TcpVelocityRobot::stop() {
  commanding_.store(false);
  if (down_ || fd_ < 0)
    return Status::fault(std::string("link down (") + down_why_ +
                         "): zero velocity not confirmed; the server stops the arm when its client goes");
  long target = 0;  // this STOP's place among all sent, the watchdog's included
  if (!send(rp::MsgType::Stop, nullptr, 0, &target)) return Status::fault("STOP could not be sent");
  const auto deadline = Clock::now() + std::chrono::duration<double>(std::max(read_timeout_, 4 * period_));
  while (Clock::now() < deadline) {
    pollfd p{fd_, POLLIN, 0};
    ::poll(&p, 1, 5);
    if (!poll_socket()) break;
    if (stops_confirmed_ >= target) return Status::ok();
  }
  return Status::fault(std::string("no STOPPED from the server") + (down_ ? std::string(": ") + down_why_ : ""));
}

void TcpVelocityRobot::log_values(VectorRef out) const {
  out(0) = static_cast<double>(last_cmd_seq_ - std::min(acked_, last_cmd_seq_));
  out(1) = static_cast<double>(flags_);
}

// ---- the driver's watchdog thread ----

void TcpVelocityRobot::watchdog_loop() {
  const auto period = std::chrono::duration<double>(period_);
  const long long limit_ns = static_cast<long long>(watchdog_periods_ * period_ * 1e9);
  int idle = 0;
  while (!quit_.load()) {
    std::this_thread::sleep_for(period);
    const long long age = Clock::now().time_since_epoch().count() - last_command_ns_.load();
    if (commanding_.load() && age > limit_ns) {
      // The host stopped commanding without stopping: bring the arm to rest.
      commanding_.store(false);
      send(rp::MsgType::Stop, nullptr, 0);
      watchdog_trips_.fetch_add(1);
    } else if (!commanding_.load() && ++idle >= 10) {
      idle = 0;
      send(rp::MsgType::Heartbeat, nullptr, 0);
    }
  }
}

// ---- fault injection ----

bool TcpVelocityRobot::supports_fault(const char* name) const {
  return spawn_ && std::strcmp(name, "kill_robot_server") == 0;
}

bool TcpVelocityRobot::inject_fault(const char* name, double) {
  if (!supports_fault(name) || !server_ || server_->finished()) return false;
  server_->kill();
  return true;
}

}  // namespace softservo::robots

#include "tcp_velocity.hpp"

#include "interruptible_wait.hpp"

#include <softservo/settings.hpp>

#include <arpa/inet.h>
#include <sys/un.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <limits>

namespace softservo::robots {

namespace rp = robot_protocol;

using detail::interruptible_sleep;
using detail::throw_if_stop_requested;

namespace {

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

}  // namespace

std::vector<ParamSpec> TcpVelocityRobot::params() { return TcpVelocitySettings::spec().params(); }

TcpVelocityRobot::TcpVelocityRobot(const Context& ctx) : base_dir_(ctx.base_dir), log_(ctx.log), period_(ctx.period) {
  const auto conf = ctx.params.as<TcpVelocitySettings>();
  std::string& socket = endpoint_.socket;
  endpoint_.host = conf.host;
  endpoint_.port = conf.port;
  if (!conf.socket.empty())
    socket = std::filesystem::path(conf.socket).is_absolute()
                 ? conf.socket
                 : (std::filesystem::path(ctx.base_dir) / conf.socket).string();
  if (socket.size() >= sizeof(sockaddr_un{}.sun_path)) throw ConfigError("socket", "path too long for a UNIX socket");
  if (!socket.empty() && conf.spawn)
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
  in_addr a{};
  if (inet_pton(AF_INET, endpoint_.host.c_str(), &a) != 1)
    throw ConfigError("host", "must be an IPv4 address, got '" + endpoint_.host + "'");
  if (spawn_) endpoint_.host = "127.0.0.1";  // a spawned server is always local
  if (!spawn_ && socket.empty() && endpoint_.port == 0)
    throw ConfigError("port", "port 0 only makes sense with spawn = true");
  const Doubles args = conf.server_args;
  if (args.size() > 3) throw ConfigError("server_args", "at most 3 values: max velocity, max acceleration, limit");
  server_args_ = args;
  link_.emplace(dof_, RobotLinkTiming{period_, connect_timeout_, read_timeout_});
}

TcpVelocityRobot::~TcpVelocityRobot() { close_all(); }

void TcpVelocityRobot::close_all() {
  quit_.store(true);
  if (watchdog_.joinable()) watchdog_.join();
  link_->close();
  if (server_) {
    server_->terminate(kRobotServerGraceS);
    server_.reset();
  }
}

// ---- start: spawn, connect, handshake (may throw) ----

void TcpVelocityRobot::spawn_server() {
  RobotServerLaunch launch;
  launch.program = server_path_;
  launch.base_dir = base_dir_;
  launch.dof = dof_;
  launch.period = period_;
  launch.connect_timeout = connect_timeout_;
  launch.limits = server_args_;
  LaunchedRobotServer launched = launch_robot_server(launch);
  server_.emplace(std::move(launched.process));
  endpoint_.port = launched.port;
}

void TcpVelocityRobot::connect_with_retries() {
  std::string why;
  for (int attempt = 1; attempt <= connect_attempts_; ++attempt) {
    throw_if_stop_requested("connecting");
    if (link_->connect(endpoint_, why)) return;
    if (attempt < connect_attempts_) {
      // An integrator watching start() wait sees why, not a silent pause.
      log_.info("cannot connect to %s:%d (attempt %d of %d): %s; retrying in %.3g s", endpoint_.host.c_str(),
                endpoint_.port, attempt, connect_attempts_, why.c_str(), retry_interval_);
      interruptible_sleep(retry_interval_, "waiting to retry the connection");
    }
  }
  throw Error("tcp_velocity: cannot connect to " + endpoint_.describe() + " after " +
              std::to_string(connect_attempts_) + " attempt(s): " + why);
}

void TcpVelocityRobot::start() {
  if (spawn_) spawn_server();
  connect_with_retries();
  max_velocity_ = std::min(max_velocity_, link_->handshake(watchdog_periods_, endpoint_.describe()));
  last_command_ns_.store(Clock::now().time_since_epoch().count());
  watchdog_ = std::thread([this] { watchdog_loop(); });
}

// ---- the loop path: no allocation, no throw ----

void TcpVelocityRobot::read(VectorRef x) {
  link_->poll();
  x = link_->position();
}

Status TcpVelocityRobot::command(VectorCRef u, double /*dt*/) {
  commanding_.store(true);
  last_command_ns_.store(Clock::now().time_since_epoch().count());
  RobotLink& link = *link_;
  if (!link.poll())
    return Status::fault(std::string("link down: ") + link.down_why() +
                         (link.down_errno() ? std::string(" (") + std::strerror(link.down_errno()) + ")" : ""));
  if (link.refused()) {
    // The server refused an earlier VELOCITY and stopped the arm: the motion
    // the host believes in did not happen. Never carry on as if it had.
    link.send(rp::MsgType::Stop, nullptr, 0);
    commanding_.store(false);
    return Status::fault("the server refused a velocity command (refused flag in STATE); STOP sent");
  }
  // Exactly: the safety layer clamps to the limit, so a value even one ulp
  // above it is a defect upstream, and the server would refuse it.
  if (u.size() != dof_ || !u.allFinite() || u.cwiseAbs().maxCoeff() > max_velocity_) {
    link.send(rp::MsgType::Stop, nullptr, 0);
    commanding_.store(false);
    return Status::fault(u.size() != dof_ ? "command has the wrong size"
                         : !u.allFinite() ? "non-finite velocity command refused (STOP sent)"
                                          : "velocity command above max_velocity refused (STOP sent)");
  }
  if (!link.send(rp::MsgType::Velocity, u.data(), dof_)) {
    const int err = errno;
    link.mark_down("send failed", err);
    return Status::fault(std::string("link down: send failed (") + std::strerror(err) + ")");
  }
  return Status::ok();
}

Status TcpVelocityRobot::stop() {
  commanding_.store(false);
  RobotLink& link = *link_;
  if (link.down() || !link.connected())
    return Status::fault(std::string("link down (") + link.down_why() +
                         "): zero velocity not confirmed; the server stops the arm when its client goes");
  long target = 0;  // this STOP's place among all sent, the watchdog's included
  if (!link.send(rp::MsgType::Stop, nullptr, 0, &target)) return Status::fault("STOP could not be sent");
  const auto deadline = Clock::now() + std::chrono::duration<double>(std::max(read_timeout_, 4 * period_));
  while (Clock::now() < deadline) {
    link.wait_readable(5);
    if (!link.poll()) break;
    if (link.stops_confirmed() >= target) return Status::ok();
  }
  return Status::fault(std::string("no STOPPED from the server") +
                       (link.down() ? std::string(": ") + link.down_why() : ""));
}

void TcpVelocityRobot::log_values(VectorRef out) const {
  out(0) = link_->ack_lag();
  out(1) = static_cast<double>(link_->flags());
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
      link_->send(rp::MsgType::Stop, nullptr, 0);
      watchdog_trips_.fetch_add(1);
    } else if (!commanding_.load() && ++idle >= 10) {
      idle = 0;
      link_->send(rp::MsgType::Heartbeat, nullptr, 0);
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

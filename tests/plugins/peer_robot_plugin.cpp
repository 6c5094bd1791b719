// Robot drivers that talk to a peer process — the reference fake peer
// `softservo-robot-server --socket {dir}/robot.sock --report` — over a UNIX
// socket in the robot protocol (docs/robot-protocol.md): one sound driver,
// and one per defect the peer checks of conformance exist for, each failing
// exactly its own check (tests/conformance/test_bites.cpp):
//
//   broken_no_timeout   waits for a STATE after each command with no
//                       timeout: a dead or hanging peer hangs the run (peer-timeout)
//   broken_stale        waits 50 ms for a STATE, then goes on with the old
//                       one as if fresh (stale-state)
//   broken_unfollowing  sends zero velocities: x never follows (follows)
//   broken_deaf_start   start() waits 1.5 s and retries without looking at
//                       the stop request (start-interrupt)
//   broken_chatty       streams the velocity from a thread of its own and
//                       keeps streaming (zeros) after stop() (quiet-after-stop)
#include <softservo/interrupt.hpp>
#include <softservo/plugin.hpp>
#include <softservo/settings.hpp>

#include <softservo/robot_protocol.hpp>

#include <sys/socket.h>
#include <sys/un.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <mutex>
#include <thread>

namespace {

using namespace softservo;
namespace rp = softservo::robot_protocol;
using Clock = std::chrono::steady_clock;

enum class Defect { none, no_timeout, stale, unfollowing, deaf_start, chatty };

constexpr int kDof = 2;
constexpr double kMaxVelocity = 0.5;

struct PeerSettings {
  std::string socket;
  double read_timeout = 0.3;
  double connect_timeout = 2.0;
  static const SettingsSpec<PeerSettings>& spec() {
    static const auto spec = [] {
      SettingsSpec<PeerSettings> s;
      s.field("socket", &PeerSettings::socket)
          .def("robot.sock")
          .doc("the peer's UNIX socket, relative to the pipeline directory");
      s.field("read_timeout", &PeerSettings::read_timeout)
          .def(0.3)
          .range(0.01, 10.0)
          .unit("s")
          .doc("no STATE for this long is a link fault");
      s.field("connect_timeout", &PeerSettings::connect_timeout)
          .def(2.0)
          .range(0.01, 10.0)
          .unit("s")
          .doc("how long start() retries connecting while the peer comes up");
      return s;
    }();
    return spec;
  }
};

std::vector<ParamSpec> peer_params() { return PeerSettings::spec().params(); }

class PeerRobot : public Robot {
 public:
  PeerRobot(const Context& ctx, Defect defect)
      : path_((std::filesystem::path(ctx.base_dir) / ctx.params.as<PeerSettings>().socket).string()),
        timeout_(ctx.params.as<PeerSettings>().read_timeout),
        connect_timeout_(ctx.params.as<PeerSettings>().connect_timeout),
        defect_(defect),
        x_(Vector::Zero(kDof)),
        stream_u_(Vector::Zero(kDof)) {}
  ~PeerRobot() override {
    quit_ = true;
    if (streamer_.joinable()) streamer_.join();
    if (fd_ >= 0) ::close(fd_);
  }
  int dof() const override { return kDof; }
  double max_velocity() const override { return kMaxVelocity; }

  void start() override {
    if (defect_ == Defect::deaf_start) std::this_thread::sleep_for(std::chrono::milliseconds(1500));
    connect_with_retries();
    const double hello[3] = {0.004, 50, kDof};
    send(rp::MsgType::Hello, hello, 3);
    const auto t0 = Clock::now();
    while (!welcomed_) {
      if (defect_ != Defect::deaf_start && stop_requested()) throw Interrupted("start() interrupted");
      if (Clock::now() - t0 > std::chrono::seconds(2)) throw Error("no WELCOME within 2 s");
      drain(10);
      if (down_) throw Error("the peer closed the connection");
    }
    last_state_ = Clock::now();
    if (defect_ == Defect::chatty) streamer_ = std::thread([this] { stream(); });
  }

  void read(VectorRef x) override {
    drain(0);
    x = x_;
  }

  Status command(VectorCRef u, double) override {
    if (!u.allFinite()) return Status::fault("non-finite command refused");
    if (u.cwiseAbs().maxCoeff() > kMaxVelocity) return Status::fault("command above the limit refused");
    drain(0);
    if (down_) return Status::fault("the peer closed the connection");
    if (defect_ == Defect::no_timeout || defect_ == Defect::stale) return command_then_wait(u);
    if (Clock::now() - last_state_ > std::chrono::duration<double>(timeout_))
      return Status::fault("no STATE within read_timeout");
    double v[kDof];
    for (int i = 0; i < kDof; ++i) v[i] = defect_ == Defect::unfollowing ? 0.0 : u(i);
    if (defect_ == Defect::chatty) {
      std::lock_guard l(stream_mutex_);
      stream_u_ = u;
    }
    return send(rp::MsgType::Velocity, v, kDof) ? Status::ok() : Status::fault("send failed");
  }

  Status stop() override {
    if (fd_ < 0 || down_) return Status::fault("no link to the peer");
    if (defect_ == Defect::chatty) {
      std::lock_guard l(stream_mutex_);
      stream_u_.setZero();  // the bug: the stream goes on, with zeros
    }
    stopped_ = false;
    if (!send(rp::MsgType::Stop, nullptr, 0)) return Status::fault("send failed");
    const auto t0 = Clock::now();
    while (!stopped_ && !down_ && Clock::now() - t0 < std::chrono::duration<double>(timeout_)) drain(5);
    return stopped_ ? Status::ok() : Status::fault("no STOPPED from the peer");
  }

 private:
  void connect_with_retries() {
    const auto t0 = Clock::now();
    for (;;) {
      fd_ = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
      sockaddr_un addr{};
      addr.sun_family = AF_UNIX;
      std::strncpy(addr.sun_path, path_.c_str(), sizeof addr.sun_path - 1);
      if (::connect(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) == 0) return;
      ::close(fd_);
      fd_ = -1;
      if (defect_ != Defect::deaf_start && stop_requested()) throw Interrupted("start() interrupted");
      if (Clock::now() - t0 > std::chrono::duration<double>(connect_timeout_))
        throw Error("cannot connect to " + path_);
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }

  // The two defective waits for a STATE after a VELOCITY.
  Status command_then_wait(VectorCRef u) {
    double v[kDof] = {u(0), u(1)};
    if (!send(rp::MsgType::Velocity, v, kDof)) return Status::fault("send failed");
    const long seen = states_;
    const auto t0 = Clock::now();
    while (states_ == seen) {
      if (defect_ == Defect::stale && down_) return Status::fault("the peer closed the connection");
      // broken_stale: after 50 ms the old state will do. broken_no_timeout: waits on.
      if (defect_ == Defect::stale && Clock::now() - t0 > std::chrono::milliseconds(50)) return Status::ok();
      drain(1);
    }
    return Status::ok();
  }

  void stream() {
    while (!quit_) {
      {
        // Sent under the lock: a velocity read before stop() zeroed it must not reach the peer after
        // stop()'s STOP (it moved the peer, and the check "stop" failed too, now and then).
        std::lock_guard l(stream_mutex_);
        double v[kDof];
        for (int i = 0; i < kDof; ++i) v[i] = stream_u_(i);
        send(rp::MsgType::Velocity, v, kDof);
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }

  bool send(rp::MsgType type, const double* v, int n) {
    std::lock_guard l(send_mutex_);
    rp::Message m;
    m.h.type = static_cast<std::uint16_t>(type);
    m.h.count = static_cast<std::uint16_t>(n);
    m.h.seq = ++seq_;
    for (int i = 0; i < n; ++i) m.v[static_cast<std::size_t>(i)] = v[i];
    return rp::send_message(fd_, m, 50);
  }

  // Takes what arrived, waiting up to `wait_ms` for something.
  void drain(int wait_ms) {
    if (fd_ < 0) return;
    pollfd p{fd_, POLLIN, 0};
    if (wait_ms > 0 && ::poll(&p, 1, wait_ms) <= 0) return;
    const ssize_t k = rp::receive_available(fd_, decoder_);
    if (k == 0 || k == -1) down_ = true;
    rp::Message m;
    std::uint32_t flags = 0;
    while (decoder_.next(m) == rp::Decoder::Result::Message) {
      if (m.type() == rp::MsgType::Welcome && m.h.count == 3 + kDof) {
        for (int i = 0; i < kDof; ++i) x_(i) = m.v[static_cast<std::size_t>(3 + i)];
        welcomed_ = true;
      } else if ((m.type() == rp::MsgType::State || m.type() == rp::MsgType::Stopped) &&
                 rp::check_state(m, kDof, flags) == nullptr) {
        for (int i = 0; i < kDof; ++i) x_(i) = m.v[static_cast<std::size_t>(i)];
        last_state_ = Clock::now();
        ++states_;
        if (m.type() == rp::MsgType::Stopped) stopped_ = true;
      }
    }
  }

  std::string path_;
  double timeout_;
  double connect_timeout_;
  Defect defect_;
  int fd_ = -1;
  rp::Decoder decoder_;
  std::uint32_t seq_ = 0;
  std::mutex send_mutex_, stream_mutex_;
  Vector x_, stream_u_;
  Clock::time_point last_state_{};
  long states_ = 0;
  bool welcomed_ = false, stopped_ = false, down_ = false;
  std::atomic<bool> quit_{false};
  std::thread streamer_;
};

template <Defect D>
struct Driver final : PeerRobot {
  explicit Driver(const Context& ctx) : PeerRobot(ctx, D) {}
};

ComponentInfo driver(const char* name, const char* what, ComponentInfo info) {
  info.name = name;
  info.description = what;
  return info;
}

}  // namespace

SOFTSERVO_PLUGIN(peer_robot_plugin,
                 driver("peer_sound", "robot-protocol driver over a UNIX socket, sound",
                        softservo::describe<Driver<Defect::none>>("x", "1.0.0", "x", peer_params())),
                 driver("broken_no_timeout", "driver that waits for a STATE with no timeout",
                        softservo::describe<Driver<Defect::no_timeout>>("x", "1.0.0", "x", peer_params())),
                 driver("broken_stale", "driver that reports a stale state as fresh after 50 ms",
                        softservo::describe<Driver<Defect::stale>>("x", "1.0.0", "x", peer_params())),
                 driver("broken_unfollowing", "driver whose commands never move the robot",
                        softservo::describe<Driver<Defect::unfollowing>>("x", "1.0.0", "x", peer_params())),
                 driver("broken_deaf_start", "driver whose start() ignores the stop request",
                        softservo::describe<Driver<Defect::deaf_start>>("x", "1.0.0", "x", peer_params())),
                 driver("broken_chatty", "driver that keeps streaming velocities after stop()",
                        softservo::describe<Driver<Defect::chatty>>("x", "1.0.0", "x", peer_params())))

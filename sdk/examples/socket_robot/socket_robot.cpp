// socket_robot — a robot driver for a robot that lives in another process:
// velocity commands out, positions in, over a UNIX socket in the softservo
// robot protocol (softservo/robot_protocol.hpp, docs/robot-protocol.md).
// Its peer here is the SDK's reference fake robot,
//
//   softservo-robot-server --socket robot.sock [--report]
//
// and a real robot needs a bridge that speaks the same protocol (or this
// driver rewritten for the robot's own). What makes it pass conformance
// with its peer (`softservo conformance socket_robot.so --peer "..."`):
//
//   * no call blocks for longer than `read_timeout`; a peer that closed the
//     link, or sent no STATE for read_timeout, is a fault at the next
//     command() — never a stale x passed off as fresh (peer-timeout,
//     stale-state);
//   * start() connects and waits for the handshake in slices of 10 ms,
//     giving up with softservo::Interrupted as soon as the host asks to stop
//     (start-interrupt);
//   * non-finite or too fast commands are refused before they are sent;
//     stop() sends STOP and returns once the peer confirmed it, and nothing
//     is sent after it until the next command() (quiet-after-stop);
//   * the loop calls (read, command) allocate nothing: one message buffer,
//     a fixed-size decoder.
#include <softservo/interrupt.hpp>
#include <softservo/plugin.hpp>
#include <softservo/robot_protocol.hpp>
#include <softservo/settings.hpp>

#include <sys/socket.h>
#include <sys/un.h>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <thread>

namespace {

using namespace softservo;
namespace rp = softservo::robot_protocol;
using Clock = std::chrono::steady_clock;

struct Settings {
  std::string socket;
  int dof = 2;
  double read_timeout = 0.2;
  double max_velocity = 0.5;

  static const SettingsSpec<Settings>& spec() {
    static const auto spec = [] {
      SettingsSpec<Settings> s;
      s.field("socket", &Settings::socket)
          .def("robot.sock")
          .doc("the peer's UNIX socket (relative: to the pipeline file's directory)");
      s.field("dof", &Settings::dof).def(2).range(1, rp::kMaxDof).doc("task coordinates (checked against the peer)");
      s.field("read_timeout", &Settings::read_timeout)
          .def(0.2)
          .range_open_closed(0.0, 10.0)
          .unit("s")
          .doc("no STATE from the peer for this long is a link fault");
      s.field("max_velocity", &Settings::max_velocity)
          .def(0.5)
          .above(0.0)
          .unit("m/s")
          .doc("largest |u_i| sent; faster commands are refused");
      return s;
    }();
    return spec;
  }
};

class SocketRobot final : public Robot {
 public:
  explicit SocketRobot(const Context& ctx) : conf_(ctx.params.as<Settings>()), period_(ctx.period) {
    const std::filesystem::path p(conf_.socket);
    path_ = p.is_absolute() ? p.string() : (std::filesystem::path(ctx.base_dir) / p).string();
    if (path_.size() >= sizeof(sockaddr_un{}.sun_path)) throw ConfigError("socket", "path too long for a UNIX socket");
    x_ = Vector::Zero(conf_.dof);
  }
  ~SocketRobot() override {
    if (fd_ >= 0) ::close(fd_);
  }
  static std::vector<ParamSpec> params() { return Settings::spec().params(); }

  int dof() const override { return conf_.dof; }
  double max_velocity() const override { return conf_.max_velocity; }

  void start() override {
    connect_until(Clock::now() + std::chrono::seconds(2));
    const double hello[3] = {period_, 25, static_cast<double>(conf_.dof)};
    if (!send(rp::MsgType::Hello, hello, 3)) throw Error("socket_robot: HELLO not sent");
    const auto deadline = Clock::now() + std::chrono::seconds(2);
    while (!welcomed_) {
      if (stop_requested()) throw Interrupted("socket_robot: interrupted while waiting for the handshake");
      if (Clock::now() > deadline) throw Error("socket_robot: no WELCOME from " + path_ + " within 2 s");
      receive(10);
      if (down_) throw Error("socket_robot: the peer closed the connection during the handshake");
    }
    last_state_ = Clock::now();
  }

  void read(VectorRef x) override {
    receive(0);
    x = x_;
  }

  Status command(VectorCRef u, double) override {
    if (!u.allFinite()) return Status::fault("non-finite command refused");
    if (u.cwiseAbs().maxCoeff() > conf_.max_velocity) return Status::fault("command above max_velocity refused");
    receive(0);
    if (down_) return Status::fault("link down: the peer closed the connection");
    if (Clock::now() - last_state_ > std::chrono::duration<double>(conf_.read_timeout))
      return Status::fault("link down: no STATE within read_timeout");
    double v[rp::kMaxDof];
    for (int i = 0; i < conf_.dof; ++i) v[i] = u(i);
    return send(rp::MsgType::Velocity, v, conf_.dof) ? Status::ok() : Status::fault("link down: send failed");
  }

  Status stop() override {
    if (fd_ < 0 || down_) return Status::fault("no link to the peer: its own watchdog stops the robot");
    stopped_ = false;
    if (!send(rp::MsgType::Stop, nullptr, 0)) return Status::fault("STOP not sent");
    const auto deadline = Clock::now() + std::chrono::duration<double>(conf_.read_timeout);
    while (!stopped_ && !down_ && Clock::now() < deadline) receive(5);
    return stopped_ ? Status::ok() : Status::fault("no STOPPED from the peer within read_timeout");
  }

 private:
  // Connects, retrying every 10 ms until `deadline` (the peer may still be
  // starting), and obeys a stop request at once.
  void connect_until(Clock::time_point deadline) {
    for (;;) {
      fd_ = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
      sockaddr_un addr{};
      addr.sun_family = AF_UNIX;
      std::memcpy(addr.sun_path, path_.c_str(), path_.size() + 1);
      if (::connect(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) == 0) return;
      ::close(fd_);
      fd_ = -1;
      if (stop_requested()) throw Interrupted("socket_robot: interrupted while connecting");
      if (Clock::now() > deadline) throw Error("socket_robot: cannot connect to " + path_);
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }

  bool send(rp::MsgType type, const double* v, int n) {
    msg_.h.type = static_cast<std::uint16_t>(type);
    msg_.h.count = static_cast<std::uint16_t>(n);
    msg_.h.seq = ++seq_;
    for (int i = 0; i < n; ++i) msg_.v[static_cast<std::size_t>(i)] = v[i];
    return rp::send_message(fd_, msg_, 50);
  }

  // Takes what has arrived (waiting up to wait_ms for something): the
  // newest STATE is x.
  void receive(int wait_ms) {
    if (fd_ < 0) return;
    pollfd p{fd_, POLLIN, 0};
    if (wait_ms > 0 && ::poll(&p, 1, wait_ms) <= 0) return;
    const ssize_t k = rp::receive_available(fd_, decoder_);
    if (k == 0 || k == -1) down_ = true;
    std::uint32_t flags = 0;
    for (rp::Decoder::Result r; (r = decoder_.next(in_)) != rp::Decoder::Result::NeedMore;) {
      if (r != rp::Decoder::Result::Message) {
        down_ = true;  // bad framing: the stream cannot be trusted any more
        return;
      }
      if (in_.type() == rp::MsgType::Welcome && !rp::check_welcome(in_, conf_.dof)) {
        for (int i = 0; i < conf_.dof; ++i) x_(i) = in_.v[3 + static_cast<std::size_t>(i)];
        welcomed_ = true;
      } else if ((in_.type() == rp::MsgType::State || in_.type() == rp::MsgType::Stopped) &&
                 !rp::check_state(in_, conf_.dof, flags)) {
        for (int i = 0; i < conf_.dof; ++i) x_(i) = in_.v[static_cast<std::size_t>(i)];
        last_state_ = Clock::now();
        stopped_ = stopped_ || in_.type() == rp::MsgType::Stopped;
      } else if (in_.type() == rp::MsgType::Error) {
        down_ = true;
      }
    }
  }

  Settings conf_;
  double period_;
  std::string path_;
  int fd_ = -1;
  rp::Decoder decoder_;
  rp::Message msg_, in_;
  std::uint32_t seq_ = 0;
  Vector x_;
  Clock::time_point last_state_{};
  bool welcomed_ = false, stopped_ = false, down_ = false;
};

}  // namespace

SOFTSERVO_PLUGIN(socket_robot, softservo::describe<SocketRobot>("socket_robot", "1.0.0",
                                                                "robot in another process, over a UNIX socket",
                                                                SocketRobot::params()))

// A scripted robot-protocol peer for the driver tests: a thread of the test
// listens on 127.0.0.1 (a free port, never another address), accepts one
// client and runs a script against it — well-behaved or not (malformed
// STATEs, refused flags, silence, garbage). Every VELOCITY the client sends is
// recorded, so a test can check that nothing non-finite or over the limit
// ever left the driver. Everything it opens is closed, its thread joined, by
// finish() or the destructor.
#pragma once

#include <softservo/robot_protocol.hpp>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <functional>
#include <stdexcept>
#include <thread>
#include <vector>

namespace softservo::testing {

namespace rp = softservo::robot_protocol;

// The client side of the script: what the fake server sees and sends.
class FakePeer {
 public:
  FakePeer(int fd, const std::atomic<bool>& quit) : fd_(fd), quit_(quit) {}

  bool quitting() const { return quit_.load(); }

  // The next complete message from the client within `timeout_s`; false on
  // a close, bad framing, the timeout or finish(). VELOCITY values are
  // recorded on the way.
  bool receive(rp::Message& m, double timeout_s) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    for (;;) {
      const auto r = decoder_.next(m);
      if (r == rp::Decoder::Result::Message) {
        if (m.type() == rp::MsgType::Velocity) velocities.emplace_back(m.v.begin(), m.v.begin() + m.h.count);
        if (m.type() == rp::MsgType::Stop) ++stops;
        return true;
      }
      if (r != rp::Decoder::Result::NeedMore) {
        link_gone_ = true;
        return false;
      }
      const auto now = std::chrono::steady_clock::now();
      if (quitting() || now >= deadline) return false;
      // At most 5 ms (quitting() is seen), never past the deadline.
      const auto left_ms = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - now).count();
      pollfd p{fd_, POLLIN, 0};
      if (::poll(&p, 1, static_cast<int>(std::min<long long>(5, left_ms))) <= 0) continue;
      const ssize_t k = rp::receive_available(fd_, decoder_);
      if (k == 0 || k == -1) {
        link_gone_ = true;
        return false;
      }
    }
  }

  // Sends `values` as a message of `type` (count = values.size() unless
  // `count` says otherwise — a lie about the length — and seq +1 each).
  bool send(rp::MsgType type, const std::vector<double>& values, int count = -1) {
    rp::Message m;
    m.h.type = static_cast<std::uint16_t>(type);
    m.h.count = static_cast<std::uint16_t>(count >= 0 ? count : static_cast<int>(values.size()));
    m.h.seq = ++seq_;
    m.h.ack = last_velocity_seq_;
    for (std::size_t i = 0; i < values.size() && i < m.v.size(); ++i) m.v[i] = values[i];
    return send_raw_message(m);
  }
  // Exactly these header fields and values (encode() writes count values).
  bool send_raw_message(const rp::Message& m) { return rp::send_message(fd_, m, 50); }
  // Exactly these bytes.
  bool send_bytes(const void* data, std::size_t n) {
    return ::send(fd_, data, n, MSG_NOSIGNAL) == static_cast<ssize_t>(n);
  }

  // Waits for HELLO and answers a proper WELCOME (dof, vmax, amax, x = 0).
  bool welcome(int dof, double vmax, double amax = 1e9) {
    rp::Message m;
    if (!receive(m, 2.0) || m.type() != rp::MsgType::Hello) return false;
    std::vector<double> w{static_cast<double>(dof), vmax, amax};
    w.resize(3 + static_cast<std::size_t>(dof), 0.0);
    return send(rp::MsgType::Welcome, w);
  }

  // Takes the client's messages for `seconds` (answering each STOP with a
  // STOPPED carrying `flags`); false once the link is gone or finish() ran.
  bool take_for(double seconds, int dof = 2, std::uint32_t flags = 0) {
    using Clock = std::chrono::steady_clock;
    return take_until(
        Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds)), dof, flags);
  }

  // Plays a well-behaved server for `seconds`: a STATE every `period` with
  // `flags`, a STOPPED for every STOP. `state` may rewrite each STATE's
  // values before it goes (a malformed one).
  //
  // STATEs keep their own clock, as the reference server's do: the client's
  // messages are taken until the next STATE is due, never "until the client
  // falls silent" — a driver commanding every period never does, and would
  // then get no STATE at all (its read_timeout fault).
  void serve(int dof, double seconds, std::uint32_t flags = 0, double period = 0.004,
             const std::function<void(std::vector<double>&, int&)>& state = {}) {
    using Clock = std::chrono::steady_clock;
    const auto end = Clock::now() + std::chrono::duration<double>(seconds);
    const auto step = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(period));
    auto next_state = Clock::now() + step;
    while (!quitting() && Clock::now() < end) {
      if (!take_until(next_state, dof, flags)) return;
      next_state += step;
      if (next_state < Clock::now()) next_state = Clock::now() + step;  // fell behind: no burst
      std::vector<double> v(static_cast<std::size_t>(dof) + 1, 0.0);
      v.back() = static_cast<double>(flags);
      int count = -1;
      if (state) state(v, count);
      if (!send(rp::MsgType::State, v, count)) return;
    }
  }

  std::vector<std::vector<double>> velocities;  // every VELOCITY received, in order
  long stops = 0;

 private:
  bool take_until(std::chrono::steady_clock::time_point due, int dof, std::uint32_t flags) {
    for (;;) {
      const double left = std::chrono::duration<double>(due - std::chrono::steady_clock::now()).count();
      if (quitting()) return false;
      if (left <= 0) return true;
      rp::Message m;
      if (!receive(m, left)) {
        if (quitting() || link_gone_) return false;
        continue;  // nothing yet: wait out the rest
      }
      if (m.type() == rp::MsgType::Velocity) last_velocity_seq_ = m.h.seq;
      if (m.type() == rp::MsgType::Stop) {
        std::vector<double> v(static_cast<std::size_t>(dof) + 1, 0.0);
        v.back() = static_cast<double>(flags);
        if (!send(rp::MsgType::Stopped, v)) return false;
      }
    }
  }

  int fd_;
  bool link_gone_ = false;  // the client closed, or its stream is corrupt
  const std::atomic<bool>& quit_;
  rp::Decoder decoder_;
  std::uint32_t seq_ = 0, last_velocity_seq_ = 0;
};

class FakeRobotServer {
 public:
  using Script = std::function<void(FakePeer&)>;

  explicit FakeRobotServer(Script script) {
    lfd_ = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = 0;  // a free port
    inet_pton(AF_INET, "127.0.0.1", &a.sin_addr);
    socklen_t len = sizeof a;
    if (lfd_ < 0 || ::bind(lfd_, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0 || ::listen(lfd_, 4) != 0 ||
        ::getsockname(lfd_, reinterpret_cast<sockaddr*>(&a), &len) != 0)
      throw std::runtime_error("fake robot server: cannot listen on 127.0.0.1");
    port_ = ntohs(a.sin_port);
    thread_ = std::thread([this, script = std::move(script)] {
      const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
      while (!quit_.load() && std::chrono::steady_clock::now() < deadline) {
        pollfd p{lfd_, POLLIN, 0};
        if (::poll(&p, 1, 10) <= 0) continue;
        cfd_ = ::accept4(lfd_, nullptr, nullptr, SOCK_CLOEXEC);
        if (cfd_ < 0) continue;
        int one = 1;
        setsockopt(cfd_, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
        FakePeer peer(cfd_, quit_);
        script(peer);
        velocities_ = std::move(peer.velocities);
        stops_ = peer.stops;
        break;
      }
      if (cfd_ >= 0) ::close(cfd_);
      cfd_ = -1;
    });
  }
  ~FakeRobotServer() { finish(); }
  FakeRobotServer(const FakeRobotServer&) = delete;
  FakeRobotServer& operator=(const FakeRobotServer&) = delete;

  int port() const { return port_; }

  // Ends the script (FakePeer::quitting() turns true), closes the
  // connection and the listening socket, joins the thread.
  void finish() {
    quit_.store(true);
    if (thread_.joinable()) thread_.join();
    if (lfd_ >= 0) ::close(lfd_);
    lfd_ = -1;
  }
  // Valid after finish().
  const std::vector<std::vector<double>>& velocities() const { return velocities_; }
  long stops() const { return stops_; }

 private:
  int lfd_ = -1, cfd_ = -1, port_ = 0;
  std::atomic<bool> quit_{false};
  std::thread thread_;
  std::vector<std::vector<double>> velocities_;
  long stops_ = 0;
};

}  // namespace softservo::testing

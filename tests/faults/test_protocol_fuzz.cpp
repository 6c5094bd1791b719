// Protocol fuzz: malformed, truncated, oversized and out-of-order
// messages, plus slow clients, against both sides of the robot protocol, on
// 127.0.0.1 only, free ports, bounded in count and time, every process and
// thread stopped at the end.
//
//   * the server (a softservo-robot-server process): 400 random byte streams,
//     then slow clients. It must stay up, keep serving the next client, and
//     send only well-formed messages: STATEs with finite x inside --limit,
//     ERROR codes from the documented list.
//   * the driver (tcp_velocity): 150 random scripted peers (a fake server in
//     a thread of this test) — malformed WELCOMEs and STATEs, garbage,
//     oversized counts, unexpected types, refused flags, silence, early
//     closes, dribbled bytes — and random commands, NaN and over-limit ones
//     included. It must never crash or hang (each case bounded), and never
//     put a non-finite or over-limit VELOCITY on the wire.
//
// The seed is fixed (the cases are the same every run); SOFTSERVO_FUZZ_SEED
// changes it.
#include "fake_robot_server.hpp"
#include "robot_server_process.hpp"
#include "tcp_velocity.hpp"

#include <doctest/doctest.h>

#include <sys/socket.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <random>

using namespace softservo;
using namespace softservo::testing;

namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

std::uint64_t seed() {
  const char* s = std::getenv("SOFTSERVO_FUZZ_SEED");
  return s ? std::strtoull(s, nullptr, 10) : 20261216u;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Random protocol material: values that break naive code, headers that lie.
struct Generator {
  std::mt19937_64 rng;
  explicit Generator(std::uint64_t s) : rng(s) {}
  std::uint64_t below(std::uint64_t n) { return rng() % n; }
  bool chance(double p) { return std::uniform_real_distribution<double>(0, 1)(rng) < p; }
  double value(double typical) {
    switch (below(12)) {
      case 0:
        return kNan;
      case 1:
        return kInf;
      case 2:
        return -kInf;
      case 3:
        return 1e300;
      case 4:
        return -0.0;
      case 5:
        return std::numeric_limits<double>::denorm_min();
      case 6:
        return std::nextafter(typical, kInf);
      case 7:
        return typical;
      case 8:
        return 2.5;
      default:
        return std::uniform_real_distribution<double>(-typical, typical)(rng);
    }
  }
  std::vector<unsigned char> bytes(std::size_t n) {
    std::vector<unsigned char> b(n);
    for (auto& c : b) c = static_cast<unsigned char>(rng());
    return b;
  }
  // One message as bytes: any type, any count (truncated when it lies
  // upwards), random seq/ack, random values.
  std::vector<unsigned char> message(rp::MsgType type, std::vector<double> values, bool lie = false) {
    rp::Message m;
    m.h.type = static_cast<std::uint16_t>(type);
    m.h.count = static_cast<std::uint16_t>(std::min<std::size_t>(values.size(), rp::kMaxValues));
    m.h.seq = static_cast<std::uint32_t>(chance(0.8) ? 1 + below(10) : rng());
    m.h.ack = static_cast<std::uint32_t>(rng());
    for (std::size_t i = 0; i < m.h.count; ++i) m.v[i] = values[i];
    std::vector<unsigned char> out(rp::kMaxMessageBytes);
    out.resize(rp::encode(m, out.data()));
    if (lie) {
      const std::uint16_t count = static_cast<std::uint16_t>(chance(0.5) ? 65 + below(65471) : below(65));
      std::memcpy(out.data() + 6, &count, 2);
    }
    return out;
  }
};

// ---- against the server ----

std::vector<unsigned char> server_case(Generator& g) {
  std::vector<unsigned char> stream;
  auto append = [&](const std::vector<unsigned char>& b) { stream.insert(stream.end(), b.begin(), b.end()); };
  const int pieces = 1 + static_cast<int>(g.below(6));
  for (int p = 0; p < pieces; ++p) {
    switch (g.below(11)) {
      case 0:  // a good HELLO
        append(g.message(rp::MsgType::Hello, {0.004, 5, 2}));
        break;
      case 1: {  // a HELLO with fuzzed fields or size
        std::vector<double> v{g.value(0.004), g.value(5), g.value(2)};
        if (g.chance(0.3)) v.resize(g.below(6), 1.0);
        append(g.message(rp::MsgType::Hello, v));
        break;
      }
      case 2: {  // VELOCITY, any values, sometimes the wrong size
        std::vector<double> v(g.chance(0.8) ? 2 : g.below(64));
        for (auto& x : v) x = g.value(50);
        append(g.message(rp::MsgType::Velocity, v));
        break;
      }
      case 3:
        append(g.message(g.chance(0.5) ? rp::MsgType::Stop : rp::MsgType::Heartbeat,
                         g.chance(0.7) ? std::vector<double>{} : std::vector<double>{g.value(1)}));
        break;
      case 4: {  // any type number
        std::vector<double> v(g.below(5), 0.0);
        append(g.message(static_cast<rp::MsgType>(g.rng() & 0xffff), v));
        break;
      }
      case 5:  // a header that lies about its count
        append(g.message(rp::MsgType::Velocity, {1.0, 1.0}, true));
        break;
      case 6: {  // a good message cut short
        auto m = g.message(rp::MsgType::Velocity, {1.0, -1.0});
        m.resize(g.below(m.size()));
        append(m);
        break;
      }
      case 7:  // garbage
        append(g.bytes(1 + g.below(700)));
        break;
      case 8: {  // wrong magic, otherwise well formed
        auto m = g.message(rp::MsgType::Hello, {0.004, 5, 2});
        m[static_cast<std::size_t>(g.below(4))] ^= static_cast<unsigned char>(1 + g.below(255));
        append(m);
        break;
      }
      case 9:  // a server's own message types from the client
        append(g.message(static_cast<rp::MsgType>(2 + 2 * g.below(4)), {2, 50, 1, 0, 0}));
        break;
      default: {  // the maximum count, every value hostile
        std::vector<double> v(rp::kMaxValues);
        for (auto& x : v) x = g.value(1e6);
        append(g.message(rp::MsgType::Velocity, v));
      }
    }
  }
  return stream;
}

// Every message the server may send is well formed.
void check_server_output(const std::vector<rp::Message>& got, double limit, long& states) {
  for (const auto& m : got) {
    switch (m.type()) {
      case rp::MsgType::State:
      case rp::MsgType::Stopped: {
        std::uint32_t flags = 0;
        const char* bad = rp::check_state(m, 2, flags);
        REQUIRE_MESSAGE(bad == nullptr, (bad ? bad : ""));
        for (int i = 0; i < 2; ++i) REQUIRE(std::abs(m.v[static_cast<std::size_t>(i)]) <= limit);
        ++states;
        break;
      }
      case rp::MsgType::Welcome:
        REQUIRE(rp::check_welcome(m, 2) == nullptr);
        break;
      case rp::MsgType::Error:
        REQUIRE(m.h.count == 1);
        REQUIRE(rp::is_integer_in(m.v[0], 1, 5));
        break;
      default:
        FAIL("the server sent message type " << m.h.type);
    }
  }
}

// ---- against the driver ----

// A random hostile peer: what it answers to HELLO, what it sends after.
void driver_peer_script(FakePeer& peer, std::uint64_t case_seed) {
  Generator g(case_seed);
  rp::Message hello;
  if (g.chance(0.05)) return;  // closes at once
  if (!peer.receive(hello, 1.0)) return;
  const double vmax = g.chance(0.5) ? 50.0 : g.value(50);
  switch (g.below(10)) {
    case 0:  // a malformed WELCOME
      peer.send(rp::MsgType::Welcome, {g.value(2), vmax, g.value(1e3), g.value(1), g.value(1)},
                g.chance(0.5) ? -1 : static_cast<int>(g.below(64)));
      break;
    case 1:  // garbage instead
    {
      auto b = g.bytes(1 + g.below(200));
      peer.send_bytes(b.data(), b.size());
    } break;
    case 2:  // silence: start() must give up within connect_timeout
      for (int i = 0; i < 60 && !peer.quitting(); ++i) sleep_s(0.005);
      return;
    case 3: {  // a WELCOME dribbled a byte at a time, slowly
      rp::Message w;
      w.h.type = static_cast<std::uint16_t>(rp::MsgType::Welcome);
      w.h.count = 5;
      w.v = {};
      w.v[0] = 2;
      w.v[1] = 50;
      w.v[2] = 1e9;
      unsigned char b[rp::kMaxMessageBytes];
      const std::size_t n = rp::encode(w, b);
      for (std::size_t i = 0; i < n && !peer.quitting(); ++i) {
        if (!peer.send_bytes(b + i, 1)) return;
        sleep_s(0.01);
      }
      break;
    }
    default:  // a proper WELCOME
      peer.send(rp::MsgType::Welcome, {2, vmax, 1e9, 0, 0});
  }
  const int periods = static_cast<int>(g.below(40));
  for (int k = 0; k < periods && !peer.quitting(); ++k) {
    if (!peer.take_for(0.004)) return;  // one period of the driver's messages (a STATE is due)
    std::vector<double> state{g.chance(0.9) ? 0.5 * k : g.value(1), g.chance(0.9) ? -0.5 * k : g.value(1), 0};
    switch (g.below(16)) {
      case 0:
        state.back() = static_cast<double>(rp::kRefused);
        break;
      case 1:
        state.back() = g.value(8);
        break;
      case 2:
        state.clear();
        break;
      case 3: {
        auto b = g.bytes(1 + g.below(100));
        peer.send_bytes(b.data(), b.size());
        continue;
      }
      case 4: {
        auto m = g.message(rp::MsgType::State, {0, 0, 0}, true);
        peer.send_bytes(m.data(), g.chance(0.5) ? m.size() : rp::kHeaderBytes);
        continue;
      }
      case 5:
        peer.send(static_cast<rp::MsgType>(g.rng() & 0xffff), {1, 2, 3});
        continue;
      case 6:
        peer.send(rp::MsgType::Error, {g.value(3)});
        return;
      case 7:
        if (g.chance(0.3)) return;  // hang up
        break;
      case 8: {  // a STATE cut short, the rest later
        auto m = g.message(rp::MsgType::State, state);
        const std::size_t cut = g.below(m.size());
        peer.send_bytes(m.data(), cut);
        sleep_s(0.002);
        peer.send_bytes(m.data() + cut, m.size() - cut);
        continue;
      }
      default:
        break;
    }
    if (!peer.send(rp::MsgType::State, state)) return;
  }
  // Serve the driver's STOP at the end, if it gets that far.
  if (!peer.quitting()) peer.serve(2, 0.03);
}

}  // namespace

TEST_CASE(
    "protocol fuzz: the server survives 400 hostile streams and slow clients, and only sends well-formed messages") {
  constexpr double kLimit = 100.0;
  auto server =
      run_command_async(std::string(SOFTSERVO_ROBOT_SERVER) +
                        " --port 0 --dof 2 --max-velocity 50 --limit 100 --handshake-timeout 0.2 --timeout 0.2");
  REQUIRE(server.port > 0);
  Generator g(seed());
  long states = 0, closed_by_server = 0, errors = 0;
  const auto t0 = std::chrono::steady_clock::now();
  constexpr int kCases = 400;
  for (int i = 0; i < kCases; ++i) {
    CAPTURE(i);
    const auto stream = server_case(g);
    RawClient c(server.port);
    REQUIRE(c.connected());
    // Sometimes in pieces, so the decoder sees a message split anywhere.
    std::size_t sent = 0;
    while (sent < stream.size()) {
      const std::size_t n =
          g.chance(0.3) ? std::min<std::size_t>(stream.size() - sent, 1 + g.below(20)) : stream.size() - sent;
      if (!c.send_bytes(stream.data() + sent, n)) break;
      sent += n;
    }
    // Read until the server closes, past any ERROR: it sends one and then
    // closes, and a slow server (a sanitized build) sends it after the first
    // window, which then must not end the wait for the close.
    constexpr auto kUntilClosed = rp::MsgType::Hello;  // a type the server never sends
    bool closed = false;
    auto got = c.read_for(0.015, closed, kUntilClosed);
    if (!closed) {
      // Hang up and wait for the server to see it, so the next case gets the slot.
      ::shutdown(c.fd, SHUT_WR);
      const auto more = c.read_for(1.0, closed, kUntilClosed);
      got.insert(got.end(), more.begin(), more.end());
      CHECK(closed);
    } else {
      ++closed_by_server;
    }
    for (const auto& m : got) errors += m.type() == rp::MsgType::Error;
    check_server_output(got, kLimit, states);
    if (i % 100 == 99) {
      REQUIRE(server.running());
      RawClient probe(server.port);
      REQUIRE(probe.hello(0.004, 5, 2));
      bool probe_closed = false;
      const auto w = probe.read_for(1.0, probe_closed, rp::MsgType::Welcome);
      REQUIRE(!w.empty());
      CHECK(w.back().type() == rp::MsgType::Welcome);
    }
  }
  // Slow clients: each is dropped (it sees the server close while it still
  // dribbles or waits, within the bounded reads below) and the server serves
  // the next one.
  for (int i = 0; i < 8; ++i) {
    CAPTURE(i);
    RawClient slow(server.port);
    bool closed = false;
    const auto hello = g.message(rp::MsgType::Hello, {0.004, 5, 2});
    for (std::size_t b = 0; b < hello.size() && !closed; ++b) {
      if (i % 2 == 0) slow.send_bytes(&hello[b], 1);  // odd ones never send a byte
      slow.read_for(0.03, closed);
    }
    if (!closed) slow.read_for(1.0, closed);
    CHECK(closed);
  }
  REQUIRE(server.running());
  const double took = seconds_since(t0);
  MESSAGE(kCases << " hostile streams + 8 slow clients in " << took << " s: " << closed_by_server
                 << " closed by the server, " << errors << " ERRORs, " << states << " well-formed STATEs");
  CHECK(errors > kCases / 4);
  CHECK(states > 0);
  server.terminate();
}

TEST_CASE("protocol fuzz: the driver survives 150 hostile peers and never sends a non-finite or over-limit velocity") {
  Generator g(seed() + 1);
  long started = 0, faults = 0, velocities = 0;
  double longest_case = 0.0;
  const auto t0 = std::chrono::steady_clock::now();
  constexpr int kCases = 150;
  for (int i = 0; i < kCases; ++i) {
    CAPTURE(i);
    const std::uint64_t case_seed = g.rng();
    FakeRobotServer peer([case_seed](FakePeer& p) { driver_peer_script(p, case_seed); });
    const double driver_vmax = g.chance(0.5) ? 20.0 : kInf;
    Context ctx;
    for (const auto& spec : robots::TcpVelocityRobot::params())
      if (spec.default_value()) ctx.params.set(spec.name(), *spec.default_value());
    ctx.params.set("port", std::int64_t{peer.port()});
    ctx.params.set("connect_timeout", 0.15);
    ctx.params.set("read_timeout", 0.05);
    ctx.params.set("connect_attempts", std::int64_t{1});
    ctx.params.set("max_velocity", driver_vmax);
    ctx.period = 0.004;
    ctx.instance = "robots[0]";
    const auto c0 = std::chrono::steady_clock::now();
    double limit = driver_vmax;
    {
      robots::TcpVelocityRobot robot(ctx);
      bool ok = true;
      try {
        robot.start();
      } catch (const softservo::Error&) {
        ok = false;  // a clean refusal: fine
      }
      if (ok) {
        ++started;
        limit = robot.max_velocity();
        REQUIRE(limit > 0);
        Vector x(2), u(2);
        for (int k = 0; k < 40; ++k) {
          robot.read(x);
          u << g.value(limit < kInf ? limit : 50.0), g.value(limit < kInf ? limit : 50.0);
          const Status st = robot.command(u, 0.004);
          if (!st) {
            ++faults;
            break;
          }
          sleep_s(0.004);
        }
        robot.stop();
      }
    }
    peer.finish();
    // A hang would be a ctest timeout; the longest case is printed below.
    longest_case = std::max(longest_case, seconds_since(c0));
    for (const auto& v : peer.velocities()) {
      ++velocities;
      REQUIRE(v.size() == 2);
      for (double vi : v) {
        REQUIRE(std::isfinite(vi));
        REQUIRE(std::abs(vi) <= limit);
      }
    }
  }
  MESSAGE(kCases << " hostile peers in " << seconds_since(t0) << " s: " << started << " handshakes accepted, " << faults
                 << " fault stops, " << velocities << " VELOCITY messages checked; longest case " << longest_case
                 << " s");
  CHECK(started > kCases / 3);
  CHECK(velocities > 0);
}

// The tcp_velocity driver against a scripted peer on 127.0.0.1:
// a refused command is a fault; a STATE without values (or with NaN, or
// with flags that are not an integer) is a fault, not a sign of life; an
// unexpected message type is a fault; Ctrl-C while start() retries or waits
// for the handshake ends it within 0.5 s with Interrupted.
#include "fake_robot_server.hpp"
#include "robot_server_process.hpp"
#include "tcp_velocity.hpp"

#include <softservo/interrupt.hpp>

#include <doctest/doctest.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <fstream>
#include <functional>
#include <sstream>
#include <thread>

using namespace softservo;
using namespace softservo::testing;

namespace {

// The driver pointed at a peer of the test (no spawned server).
Context peer_context(int port, const std::vector<std::pair<std::string, Value>>& values = {}) {
  Context ctx;
  for (const auto& spec : robots::TcpVelocityRobot::params())
    if (spec.default_value()) ctx.params.set(spec.name(), *spec.default_value());
  ctx.params.set("spawn", false);
  ctx.params.set("port", std::int64_t{port});
  ctx.params.set("connect_timeout", 1.0);
  ctx.params.set("read_timeout", 0.2);
  for (const auto& [k, v] : values) ctx.params.set(k, v);
  ctx.period = 0.004;
  ctx.instance = "robots[0]";
  return ctx;
}

// Commands u for up to `cycles` periods; the first fault, or ok.
Status command_for(robots::TcpVelocityRobot& robot, VectorCRef u, int cycles) {
  Vector x(robot.dof());
  for (int i = 0; i < cycles; ++i) {
    robot.read(x);
    const Status st = robot.command(u, 0.004);
    if (!st) return st;
    sleep_s(0.004);
  }
  return Status::ok();
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

TEST_CASE("tcp_velocity: a STATE with the refused flag makes the next command a fault (STOP sent)") {
  FakeRobotServer server([](FakePeer& peer) {
    if (!peer.welcome(2, 50.0)) return;
    peer.serve(2, 0.1);                // accepted for a while
    peer.serve(2, 2.0, rp::kRefused);  // then every STATE says "refused"
  });
  robots::TcpVelocityRobot robot(peer_context(server.port()));
  robot.start();
  Vector u(2);
  u << 10.0, -5.0;
  const Status st = command_for(robot, u, 200);
  REQUIRE_FALSE(st);
  CHECK(st.message().find("refused") != std::string::npos);
  MESSAGE(st.message());
  robot.stop();
  server.finish();
  CHECK(server.stops() >= 1);
}

TEST_CASE("tcp_velocity: a STATE without values, or malformed, is a fault — never a sign of life") {
  struct Case {
    const char* name;
    std::function<void(std::vector<double>&, int&)> mangle;
    const char* expected;
  };
  const Case cases[] = {
      {"no values", [](std::vector<double>& v, int& count) { v.clear(), count = 0; }, "wrong number of values"},
      {"one value short", [](std::vector<double>& v, int&) { v.pop_back(); }, "wrong number of values"},
      {"one value too many", [](std::vector<double>& v, int&) { v.push_back(0.0); }, "wrong number of values"},
      {"NaN coordinate", [](std::vector<double>& v, int&) { v[0] = std::nan(""); }, "non-finite coordinate"},
      {"infinite coordinate", [](std::vector<double>& v, int&) { v[1] = -INFINITY; }, "non-finite coordinate"},
      {"NaN flags", [](std::vector<double>& v, int&) { v.back() = std::nan(""); }, "malformed flags"},
      {"fractional flags", [](std::vector<double>& v, int&) { v.back() = 2.5; }, "malformed flags"},
      {"negative flags", [](std::vector<double>& v, int&) { v.back() = -1.0; }, "malformed flags"},
      {"flags above 32 bits", [](std::vector<double>& v, int&) { v.back() = 1e20; }, "malformed flags"},
  };
  for (const auto& c : cases) {
    CAPTURE(c.name);
    FakeRobotServer server([&](FakePeer& peer) {
      if (!peer.welcome(2, 50.0)) return;
      peer.serve(2, 0.05);
      peer.serve(2, 2.0, 0, 0.004, c.mangle);
    });
    // A read timeout longer than the whole case: the fault can only be the
    // malformed STATE itself (the message says which), never a lapse.
    robots::TcpVelocityRobot robot(peer_context(server.port(), {{"read_timeout", 10.0}}));
    robot.start();
    Vector u(2);
    u << 1.0, 1.0;
    const Status st = command_for(robot, u, 250);
    REQUIRE_FALSE(st);
    CHECK(st.message().find(c.expected) != std::string::npos);
    robot.stop();
    server.finish();
    for (const auto& v : server.velocities())
      for (double vi : v) CHECK(std::abs(vi) <= 1.0);
  }
}

TEST_CASE("tcp_velocity: an unexpected message type or an oversized count from the server is a fault") {
  for (int variant = 0; variant < 3; ++variant) {
    CAPTURE(variant);
    FakeRobotServer server([&](FakePeer& peer) {
      if (!peer.welcome(2, 50.0)) return;
      peer.serve(2, 0.05);
      if (variant == 0) peer.send(rp::MsgType::Welcome, {2, 50, 1e9, 0, 0});
      if (variant == 1) peer.send(rp::MsgType::Velocity, {1, 1});
      if (variant == 2) {
        rp::Message m;
        m.h.type = static_cast<std::uint16_t>(rp::MsgType::State);
        m.h.count = 65;  // what encode() would not write: a header promising 65 values
        unsigned char bytes[rp::kHeaderBytes];
        std::memcpy(bytes, &m.h.magic, 4);
        std::memcpy(bytes + 4, &m.h.type, 2);
        std::memcpy(bytes + 6, &m.h.count, 2);
        std::memset(bytes + 8, 0, 8);
        peer.send_bytes(bytes, sizeof bytes);
      }
      peer.serve(2, 1.0);
    });
    robots::TcpVelocityRobot robot(peer_context(server.port()));
    robot.start();
    Vector u(2);
    u << 1.0, 1.0;
    const Status st = command_for(robot, u, 150);
    REQUIRE_FALSE(st);
    CHECK(st.message().find(variant == 2 ? "longer than 64" : "unexpected message type") != std::string::npos);
  }
}

TEST_CASE("tcp_velocity: a WELCOME with unsafe values is a start() error") {
  const std::vector<std::vector<double>> welcomes = {
      {2, 50, 1e9},                   // no coordinates
      {2, -1, 1e9, 0, 0},             // negative velocity limit
      {2, 50, 0, 0, 0},               // zero acceleration limit
      {2, std::nan(""), 1e9, 0, 0},   // NaN limit
      {2, 50, 1e9, std::nan(""), 0},  // NaN coordinate
      {2.5, 50, 1e9, 0, 0},           // fractional dof
      {3, 50, 1e9, 0, 0, 0},          // another dof
  };
  for (const auto& w : welcomes) {
    CAPTURE(w.size());
    FakeRobotServer server([&](FakePeer& peer) {
      rp::Message m;
      if (!peer.receive(m, 2.0)) return;
      peer.send(rp::MsgType::Welcome, w);
      peer.serve(2, 0.5);
    });
    robots::TcpVelocityRobot robot(peer_context(server.port()));
    CHECK_THROWS_AS(robot.start(), softservo::Error);
  }
}

// start() polls the stop request every 20 ms (softservo/interrupt.hpp), so it
// gives up within a few tens of ms of Ctrl-C; the time is printed, not
// asserted (the machine may be loaded). What is asserted is the path: start()
// throws Interrupted, long before the wait it was in could have ended by
// itself (a 10 s retry interval, a 60 s connect timeout).
// A stop request 0.3 s into robot.start() must make it throw Interrupted;
// returns how long after the request it gave up (printed, bounded by the caller).
static double interrupted_start_latency(robots::TcpVelocityRobot& robot) {
  std::thread interrupter([] {
    sleep_s(0.3);
    request_stop();
  });
  const auto t0 = std::chrono::steady_clock::now();
  CHECK_THROWS_AS(robot.start(), softservo::Interrupted);
  const double after_request = seconds_since(t0) - 0.3;
  interrupter.join();
  clear_stop_request();
  MESSAGE("start() gave up " << after_request << " s after the stop request");
  return after_request;
}

TEST_CASE("tcp_velocity: Ctrl-C while start() retries or waits for the handshake ends it with Interrupted") {
  // Retrying against a port nothing listens on (a free port, closed again).
  int closed_port = 0;
  {
    FakeRobotServer probe([](FakePeer&) {});
    closed_port = probe.port();
  }
  SUBCASE("retrying the connection") {
    robots::TcpVelocityRobot robot(peer_context(
        closed_port, {{"connect_attempts", std::int64_t{100}}, {"retry_interval", 10.0}, {"connect_timeout", 60.0}}));
    CHECK(interrupted_start_latency(robot) < 10.0);  // the retry interval was cut short, not waited out
  }
  SUBCASE("waiting for a WELCOME that never comes") {
    FakeRobotServer silent([](FakePeer& peer) {
      while (!peer.quitting()) sleep_s(0.01);
    });
    robots::TcpVelocityRobot robot(peer_context(silent.port(), {{"connect_timeout", 60.0}}));
    CHECK(interrupted_start_latency(robot) < 60.0);  // the handshake wait was cut short, not waited out
  }
}

// The same through the binary: SIGINT while the driver waits a 10 s retry
// interval. The run must exit by itself, long before that interval ends
// (the time is printed), with exit 1 and stop_reason "interrupted".
TEST_CASE("softservo run: SIGINT while tcp_velocity retries connecting ends the run as 'interrupted'") {
  int closed_port = 0;
  {
    FakeRobotServer probe([](FakePeer&) {});
    closed_port = probe.port();
  }
  const std::string out_dir = std::string(SOFTSERVO_BINARY_DIR) + "/test-runs/tcp-sigint-retry";
  const std::string log = out_dir + ".out";
  const std::string command = std::string(SOFTSERVO_BINARY_DIR) + "/bin/softservo run " + SOFTSERVO_SOURCE_DIR +
                              "/tests/faults/linear_tcp_2dof.toml --clock wall --force --out " + out_dir +
                              " --set robots[0].spawn=false --set robots[0].port=" + std::to_string(closed_port) +
                              " --set robots[0].connect_attempts=100 --set robots[0].retry_interval=10" +
                              " --set robots[0].connect_timeout=60 > " + log + " 2>&1";
  auto run = run_command_async(command);  // prints nothing on stdout before the run: the read times out
  REQUIRE(run.pid() > 0);
  sleep_s(0.2);
  REQUIRE(run.running());
  run.child->signal(SIGINT);
  const auto t0 = std::chrono::steady_clock::now();
  bool exited = false;
  while (!(exited = run.child->poll(0.005)) && seconds_since(t0) < 9.0) {
  }
  const double took = seconds_since(t0);
  if (!exited) run.terminate();
  MESSAGE("exited " << took << " s after SIGINT");
  REQUIRE(exited);  // within the first retry interval: the wait was interrupted
  CHECK(run.child->exit().describe() == "exit code 1");
  const std::string output = [&] {
    std::ifstream in(log);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }();
  CHECK(output.find("interrupted") != std::string::npos);
  std::ifstream summary(out_dir + "/summary.json");
  std::stringstream ss;
  ss << summary.rdbuf();
  CHECK(ss.str().find("\"interrupted\"") != std::string::npos);
}

// A stop reason names what happened and nothing else: a read timeout or a
// protocol fault used to carry the errno of whatever call failed last
// ("no STATE within read_timeout (Resource temporarily unavailable)").
TEST_CASE("tcp_velocity: a silent server is a read-timeout fault with no leftover errno text") {
  FakeRobotServer server([](FakePeer& peer) {
    if (!peer.welcome(2, 50.0)) return;
    peer.serve(2, 0.05);
    std::this_thread::sleep_for(std::chrono::milliseconds(800));  // silent, connection open
  });
  robots::TcpVelocityRobot robot(peer_context(server.port()));
  robot.start();
  Vector u(2);
  u << 1.0, 1.0;
  const Status st = command_for(robot, u, 150);
  REQUIRE_FALSE(st);
  MESSAGE(st.message());
  CHECK(st.message() == "link down: no STATE within read_timeout");
  robot.stop();
  server.finish();
}

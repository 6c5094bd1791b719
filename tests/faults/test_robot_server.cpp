// softservo-robot-server as an adversary would use it: every
// unsafe option and HELLO field refused, every out-of-protocol message
// answered with its documented ERROR code, and clients that never say
// HELLO, dribble bytes or never read are dropped instead of holding the
// one client slot forever.
#include "robot_server_process.hpp"

#include "../command_runner.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

using namespace softservo::testing;
namespace rp = softservo::robot_protocol;

namespace {

const std::string kServer = SOFTSERVO_ROBOT_SERVER;

ServerProcess start_server(const std::string& args) {
  auto s = run_command_async(kServer + " --port 0 " + args);
  REQUIRE(s.port > 0);
  return s;
}

// A well-behaved client gets its WELCOME: the server is still serving.
bool serves_a_new_client(int port, int dof = 2) {
  RawClient c(port);
  if (!c.connected() || !c.hello(0.004, 5, dof)) return false;
  bool closed = false;
  const auto got = c.read_for(2.0, closed, rp::MsgType::Welcome);
  return !got.empty() && got.back().type() == rp::MsgType::Welcome;
}

}  // namespace

TEST_CASE("softservo-robot-server: every unsafe or malformed option is one error line and exit 2") {
  const std::vector<std::string> bad = {"--max-acceleration -1",
                                        "--max-acceleration 0",
                                        "--max-acceleration nan",
                                        "--max-velocity -1",
                                        "--max-velocity 0",
                                        "--max-velocity 1e999",
                                        "--limit -1",
                                        "--limit 0",
                                        "--dof 2.7",
                                        "--dof 0",
                                        "--dof 33",
                                        "--dof x",
                                        "--port 2.7",
                                        "--port -1",
                                        "--port 70000",
                                        "--port 1e3",
                                        "--initial ,",
                                        "--initial 1,",
                                        "--initial 1,,2",
                                        "--initial ''",
                                        "--initial 1,2,3",
                                        "--initial nan",
                                        "--limit 1 --initial 5",
                                        "--initial 0,3 --limit 2",
                                        "--period 0",
                                        "--period 2",
                                        "--period -0.004",
                                        "--timeout 0",
                                        "--timeout -1",
                                        "--timeout inf",
                                        "--handshake-timeout 0",
                                        "--host 999.1.1.1",
                                        "--bogus",
                                        "--period",
                                        "--dof 2 --initial 1,2,3,4"};
  for (const auto& args : bad) {
    CAPTURE(args);
    const auto r = run_command(kServer + " --port 0 --once " + args);
    CHECK(r.exit_code == 2);
    CHECK(r.output.rfind("error: ", 0) == 0);
    CHECK(std::count(r.output.begin(), r.output.end(), '\n') == 1);
  }
}

TEST_CASE("softservo-robot-server: HELLO fields are checked (ERROR 2, or 3 for another dof)") {
  auto server = start_server("--dof 2 --handshake-timeout 2");
  struct Hello {
    std::vector<double> v;
    int code;
  };
  const double nan = std::nan("");
  const std::vector<Hello> hellos = {
      {{0.004, 1e9, 2}, 2},  // a watchdog that is in effect off
      {{0.004, 0, 2}, 2},     {{0.004, 2.5, 2}, 2},
      {{0.004, nan, 2}, 2},   {{0.004, -3, 2}, 2},
      {{0, 5, 2}, 2},         {{-1, 5, 2}, 2},
      {{nan, 5, 2}, 2},       {{5, 5, 2}, 2},
      {{0.004, 5, 2.7}, 2},   {{0.004, 5, nan}, 2},
      {{0.004, 5, 1e300}, 2}, {{0.004, 5}, 2},
      {{0.004, 5, 2, 0}, 2},  {{}, 2},
      {{0.004, 5, 3}, 3},     {{0.004, 5, 1}, 3},
  };
  for (const auto& h : hellos) {
    CAPTURE(h.v.size());
    CAPTURE(h.code);
    RawClient c(server.port);
    REQUIRE(c.connected());
    REQUIRE(c.send(rp::MsgType::Hello, h.v));
    CHECK(c.error_code() == h.code);
  }
  CHECK(serves_a_new_client(server.port));
}

TEST_CASE("softservo-robot-server: out-of-order, oversized and corrupt messages get their documented codes") {
  auto server = start_server("--dof 1 --handshake-timeout 2");
  SUBCASE("before HELLO: VELOCITY, STOP, HEARTBEAT, a server-only type, an unknown type") {
    for (int type : {3, 5, 7, 2, 4, 6, 8, 0, 99, 65535}) {
      CAPTURE(type);
      RawClient c(server.port);
      REQUIRE(c.send(static_cast<rp::MsgType>(type), {}));
      CHECK(c.error_code() == rp::kBadHello);
    }
  }
  SUBCASE("after HELLO: a second HELLO, a server-only type, STOP or HEARTBEAT with values") {
    const std::vector<std::pair<int, std::vector<double>>> msgs = {
        {1, {0.004, 5, 1}}, {2, {1, 2, 3, 0}}, {4, {0, 0}}, {8, {1}}, {5, {1.0}}, {7, {0.0}}, {42, {}}};
    for (const auto& [type, v] : msgs) {
      CAPTURE(type);
      RawClient c(server.port);
      REQUIRE(c.hello(0.004, 5, 1));
      REQUIRE(c.send(static_cast<rp::MsgType>(type), v, 2));
      CHECK(c.error_code() == rp::kBadHello);
    }
  }
  SUBCASE("count > 64 answers code 4, a wrong magic code 1") {
    for (int count : {65, 100, 65535}) {
      CAPTURE(count);
      RawClient c(server.port);
      REQUIRE(c.hello(0.004, 5, 1));
      unsigned char header[rp::kHeaderBytes] = {};
      const std::uint32_t magic = rp::kMagic;
      const std::uint16_t type = 3, n = static_cast<std::uint16_t>(count);
      std::memcpy(header, &magic, 4);
      std::memcpy(header + 4, &type, 2);
      std::memcpy(header + 6, &n, 2);
      REQUIRE(c.send_bytes(header, sizeof header));
      CHECK(c.error_code() == rp::kTooLong);
    }
    RawClient c(server.port);
    const char junk[16] = "GET / HTTP/1.1\r";
    REQUIRE(c.send_bytes(junk, sizeof junk));
    CHECK(c.error_code() == rp::kBadMagic);
  }
  CHECK(serves_a_new_client(server.port, 1));
}

TEST_CASE("softservo-robot-server: a client that never sends HELLO, or dribbles it, is dropped; the next is served") {
  auto server = start_server("--dof 2 --handshake-timeout 0.3 --timeout 0.3");
  SUBCASE("silent after connecting") {
    RawClient idle(server.port);
    REQUIRE(idle.connected());
    const auto t0 = std::chrono::steady_clock::now();
    CHECK(idle.error_code(3.0) == rp::kTimeout);
    const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    MESSAGE("silent client dropped after " << took << " s");
  }
  SUBCASE("HELLO dribbled one byte per 50 ms (keeps bytes coming, never completes in time)") {
    RawClient slow(server.port);
    rp::Message m;
    m.h.type = static_cast<std::uint16_t>(rp::MsgType::Hello);
    m.h.count = 3;
    m.h.seq = 1;
    m.v[0] = 0.004;
    m.v[1] = 5;
    m.v[2] = 2;
    unsigned char bytes[rp::kMaxMessageBytes];
    const std::size_t n = rp::encode(m, bytes);
    bool sent_all = true;
    for (std::size_t i = 0; i < n && sent_all; ++i) {
      sent_all = slow.send_bytes(bytes + i, 1);
      sleep_s(0.05);
    }
    CHECK(slow.error_code(1.0) == rp::kTimeout);  // already closed while dribbling
  }
  SUBCASE("after HELLO, a VELOCITY dribbled byte by byte: no complete message for --timeout") {
    RawClient slow(server.port);
    REQUIRE(slow.hello(0.004, 5, 2));
    const unsigned char header[4] = {'S', 'R', 'P', '1'};
    bool closed = false;
    for (int i = 0; i < 40 && !closed; ++i) {
      slow.send_bytes(header + (i % 4), 1);
      slow.read_for(0.025, closed);
    }
    CHECK(closed);
  }
  SUBCASE("a client that never reads its STATE") {
    RawClient deaf(server.port, 1024);
    REQUIRE(deaf.hello(0.004, 5, 2));
    // Keep the link alive on the input side; never read. Meanwhile the
    // slot is taken (a second client is closed at once) until the server
    // gives up on the deaf one.
    bool freed = false;
    const auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < 250 && !freed; ++i) {
      deaf.send(rp::MsgType::Heartbeat, {}, static_cast<std::uint32_t>(2 + i));
      sleep_s(0.02);
      freed = serves_a_new_client(server.port);
    }
    CHECK(freed);
    MESSAGE("a client that never reads was dropped after "
            << std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() << " s");
  }
  CHECK(serves_a_new_client(server.port));
  CHECK(server.running());
}

TEST_CASE("softservo-robot-server: a refused VELOCITY sets the refused flag and stops the arm") {
  auto server = start_server("--dof 2 --max-velocity 50");
  RawClient c(server.port);
  REQUIRE(c.hello(0.004, 100, 2));
  REQUIRE(c.send(rp::MsgType::Velocity, {50.0, -50.0}, 2));  // exactly at the limit: accepted
  bool closed = false;
  auto got = c.read_for(0.05, closed);
  REQUIRE(!got.empty());
  std::uint32_t flags = 0;
  CHECK(rp::check_state(got.back(), 2, flags) == nullptr);
  CHECK((flags & rp::kRefused) == 0);
  CHECK((flags & rp::kMoving) != 0);
  REQUIRE(c.send(rp::MsgType::Velocity, {std::nextafter(50.0, 100.0), 0.0}, 3));  // one ulp above
  got = c.read_for(0.05, closed);
  REQUIRE(!got.empty());
  CHECK(rp::check_state(got.back(), 2, flags) == nullptr);
  CHECK((flags & rp::kRefused) != 0);
  CHECK((flags & rp::kMoving) == 0);
}

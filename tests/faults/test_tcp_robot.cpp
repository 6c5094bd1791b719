// The tcp_velocity driver against a real softservo-robot-server process on
// 127.0.0.1 (never another address): handshake, motion, watchdogs on both
// sides, refusal of bad commands, a killed server stopping the run.
#include "robot_server_process.hpp"
#include "run_support.hpp"
#include "tcp_velocity.hpp"

#include <doctest/doctest.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/wait.h>

#include <chrono>
#include <thread>

using namespace softservo;
using namespace softservo::testing;
using softservo::host::FaultCause;
using softservo::host::StopKind;
namespace rp = softservo::robot_protocol;

namespace {

Context driver_context(const std::vector<std::pair<std::string, Value>>& values) {
  Context ctx;
  for (const auto& spec : robots::TcpVelocityRobot::params())
    if (spec.default_value()) ctx.params.set(spec.name(), *spec.default_value());
  ctx.params.set("spawn", true);
  ctx.params.set("server_path", std::string(SOFTSERVO_ROBOT_SERVER));
  for (const auto& [k, v] : values) ctx.params.set(k, v);
  ctx.period = 0.004;
  ctx.instance = "robots[0]";
  return ctx;
}

}  // namespace

TEST_CASE("tcp_velocity: handshake, motion at the commanded velocity, confirmed stop") {
  robots::TcpVelocityRobot robot(driver_context({}));
  robot.start();
  Vector x(2), u(2);
  robot.read(x);
  CHECK(x.isZero());
  u << 10.0, -5.0;
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < 50; ++i) {
    REQUIRE(robot.command(u, 0.004));
    sleep_s(0.004);
    robot.read(x);
  }
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // The server integrates in real time, so x ≈ u·elapsed — never more (it
  // cannot run ahead of the clock); less when a loaded machine starves its
  // ticks. The direction is exact.
  CHECK(x(0) > 0.0);
  CHECK(x(0) <= 10.0 * elapsed * 1.05);
  CHECK(x(1) == doctest::Approx(-0.5 * x(0)));
  MESSAGE("x0 = " << x(0) << " after " << elapsed << " s at 10 units/s");
  CHECK(robot.stop());
  Vector held(2);
  robot.read(held);
  sleep_s(0.05);
  robot.read(x);
  CHECK((x - held).norm() < 1e-12);  // at rest after the confirmed stop
}

TEST_CASE("tcp_velocity: non-finite and over-limit commands are refused, the arm stops") {
  robots::TcpVelocityRobot robot(driver_context({{"max_velocity", 20.0}}));
  robot.start();
  Vector u(2);
  u << std::nan(""), 0.0;
  const Status bad = robot.command(u, 0.004);
  CHECK_FALSE(bad);
  CHECK(bad.message().find("non-finite") != std::string::npos);
  u << 25.0, 0.0;
  CHECK_FALSE(robot.command(u, 0.004));
  CHECK(robot.max_velocity() == 20.0);
  CHECK(robot.stop());
}

TEST_CASE("tcp_velocity: the driver's watchdog stops the arm when the host stops commanding") {
  robots::TcpVelocityRobot robot(driver_context({{"watchdog_periods", std::int64_t{5}}}));
  robot.start();
  Vector u(2), x(2), x_later(2);
  u << 10.0, 10.0;
  REQUIRE(robot.command(u, 0.004));
  sleep_s(0.1);  // 25 periods without a command
  robot.read(x);
  sleep_s(0.05);
  robot.read(x_later);
  CHECK(robot.watchdog_trips() >= 1);
  CHECK((x_later - x).norm() < 1e-12);
  CHECK(x(0) > 0.0);
  CHECK(x(0) < 10.0 * 0.1);  // it moved for ~5 periods, not for the whole 0.1 s
}

TEST_CASE("softservo-robot-server: its own watchdog stops a client that goes silent") {
  // A raw client: HELLO, one VELOCITY, then silence (no driver, no heartbeat).
  auto server = run_command_async(std::string(SOFTSERVO_ROBOT_SERVER) + " --port 0 --dof 1 --once --timeout 2");
  REQUIRE(server.port > 0);
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(server.port));
  inet_pton(AF_INET, "127.0.0.1", &a.sin_addr);
  REQUIRE(::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0);
  rp::Message m;
  m.h.type = static_cast<std::uint16_t>(rp::MsgType::Hello);
  m.h.count = 3;
  m.h.seq = 1;
  m.v[0] = 0.004;
  m.v[1] = 5;
  m.v[2] = 1;
  REQUIRE(rp::send_message(fd, m));
  m.h.type = static_cast<std::uint16_t>(rp::MsgType::Velocity);
  m.h.count = 1;
  m.h.seq = 2;
  m.v[0] = 1.0;
  REQUIRE(rp::send_message(fd, m));
  sleep_s(0.15);
  rp::Decoder d;
  rp::Message in;
  double x = 0.0, flags = 0.0;
  std::uint32_t ack = 0;
  while (rp::receive_available(fd, d) > 0)
    while (d.next(in) == rp::Decoder::Result::Message)
      if (in.type() == rp::MsgType::State) {
        x = in.v[0];
        flags = in.v[1];
        ack = in.h.ack;
      }
  CHECK(ack == 2);
  CHECK((static_cast<std::uint32_t>(flags) & rp::kWatchdog) != 0);
  CHECK(x == doctest::Approx(5 * 0.004).epsilon(0.5));  // moved ~5 periods, then stopped
  ::close(fd);
  server.wait();
}

TEST_CASE("tcp_velocity: nothing listening is a start() error after the configured attempts, quickly") {
  robots::TcpVelocityRobot robot(driver_context(
      {{"spawn", false}, {"port", std::int64_t{1}}, {"connect_attempts", std::int64_t{2}}, {"retry_interval", 0.05}}));
  const auto t0 = std::chrono::steady_clock::now();
  CHECK_THROWS_WITH_AS(robot.start(), doctest::Contains("after 2 attempt(s)"), softservo::Error);
  CHECK(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() < 2.0);
}

TEST_CASE("robot server killed mid-run: the run stops within 2 periods with a clear reason") {
  const std::string extra = std::string("[[faults]]\ntype = \"kill_robot_server\"\nat = 0.3\n");
  auto o = run_config("tests/faults/linear_tcp_2dof.toml", extra,
                      {std::string("robots[0].server_path=\"") + SOFTSERVO_ROBOT_SERVER + "\""}, "faults-kill-server",
                      host::Clock::Wall);
  CHECK_FALSE(o.result.converged);
  // EOF or a reset, depending on whether the server had unread input when it died.
  const bool closed =
      o.result.stop.cause == FaultCause::RobotRefused &&
      o.result.stop.message.rfind("robots[0] refused the command: link down: the server closed the connection", 0) == 0;
  const bool reset =
      o.result.stop.cause == FaultCause::RobotRefused &&
      o.result.stop.message.rfind("robots[0] refused the command: link down: the server reset the connection", 0) == 0;
  CHECK((closed || reset));
  const double dt = o.cfg.task.period;
  CHECK(o.result.time_s >= 0.3 - 1e-9);
  CHECK(o.result.time_s <= 0.3 + 2 * dt + 1e-9);
  MESSAGE("stop " << (o.result.time_s - 0.3) / dt << " periods after the kill; reason: " << o.result.stop.text());
  const LogCheck c = check_log(o, 2);
  CHECK(c.complete);
  CHECK(c.all_finite_u);
  CHECK(c.max_abs_u <= 50.0);
}

TEST_CASE("the linear task converges through tcp_velocity in wall-clock time") {
  auto o = run_config("tests/faults/linear_tcp_2dof.toml", "",
                      {std::string("robots[0].server_path=\"") + SOFTSERVO_ROBOT_SERVER + "\""}, "tcp-converge",
                      host::Clock::Wall);
  CHECK(o.result.converged);
  CHECK(o.result.robots_stopped);
  const LogCheck c = check_log(o, 2);
  CHECK(c.complete);
  CHECK(c.max_abs_u <= 50.0);
  MESSAGE("tcp run: " << o.result.cycles << " cycles, deadline misses " << o.result.deadline_misses << ", jitter p99 "
                      << o.result.jitter_us.p99 << " us");
}

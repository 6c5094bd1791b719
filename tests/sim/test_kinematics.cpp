// TX-60 kinematics and the sim.arm / sim.rotary drivers.
#include "sim/kinematics.hpp"
#include "sim_test_util.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

using namespace softservo::sim;

TEST_CASE("TX-60 forward kinematics: straight up at q = 0") {
  ArmKinematics k;
  const auto T = k.forward(Vector6d::Zero());
  CHECK(T.translation().x() == doctest::Approx(0).epsilon(1e-12));
  CHECK(T.translation().y() == doctest::Approx(0.020));
  CHECK(T.translation().z() == doctest::Approx(0.375 + 0.290 + 0.310 + 0.070 + 0.10));
  CHECK(T.linear().col(2).z() == doctest::Approx(1.0));
}

TEST_CASE("TX-60 Jacobian agrees with finite differences of the forward kinematics") {
  ArmKinematics k;
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  for (int trial = 0; trial < 20; ++trial) {
    Vector6d q;
    for (int i = 0; i < 6; ++i) q[i] = u(rng);
    const Matrix6d J = k.jacobian(q);
    const auto T = k.forward(q);
    const double h = 1e-6;
    for (int i = 0; i < 6; ++i) {
      Vector6d qp = q, qm = q;
      qp[i] += h;
      qm[i] -= h;
      const auto Tp = k.forward(qp), Tm = k.forward(qm);
      const Eigen::Vector3d v = (Tp.translation() - Tm.translation()) / (2 * h);
      const Eigen::Vector3d w = orientation_error(Tp.linear(), Tm.linear()) / (2 * h);
      CHECK((v - J.block<3, 1>(0, i)).norm() < 1e-7);
      CHECK((w - J.block<3, 1>(3, i)).norm() < 1e-7);
    }
    (void)T;
  }
}

TEST_CASE("inverse kinematics reaches the default grasp, tool down, within the limits") {
  auto w = simtest::world();
  ArmKinematics k;
  Eigen::Isometry3d target = Eigen::Isometry3d::Identity();
  target.linear() << 1, 0, 0, 0, -1, 0, 0, 0, -1;
  target.translation() = w->body().grasp_center(0);
  Vector6d q;
  REQUIRE(k.inverse(target, Vector6d(0, 0.35, 1.9, 0, 0.87, 0), q));
  const auto T = k.forward(q);
  CHECK((T.translation() - target.translation()).norm() < 1e-9);
  CHECK(k.within_limits(q));
}

TEST_CASE("resolved-rate control follows the commanded Cartesian velocity within 1%") {
  auto w = simtest::world();
  SimArm arm(simtest::context(SimArm::params(), {}, w.get()));
  w->start();
  const auto R0 = arm.tool_pose().linear();
  const double z0 = arm.tool_pose().translation().z();
  Eigen::Vector2d x, xn;
  const double dt = 0.004;
  const Eigen::Vector2d u(0.012, -0.02);  // m/s
  double worst = 0;
  for (int k = 0; k < 500; ++k) {
    arm.read(x);
    REQUIRE(arm.command(u, dt).is_ok());
    arm.read(xn);
    const Eigen::Vector2d v = (xn - x) / dt;
    worst = std::max(worst, (v - u).norm() / u.norm());
  }
  std::printf("resolved rate: worst relative velocity error %.3e over 500 steps\n", worst);
  CHECK(worst < 0.01);
  CHECK(std::abs(arm.tool_pose().translation().z() - z0) < 1e-5);
  CHECK(orientation_error(R0, arm.tool_pose().linear()).norm() < 1e-5);
  // Position after 2 s: exactly the integral of u (within the drift the hold gain removes).
  CHECK(xn.x() == doctest::Approx(w->body().grasp_center(0).x() + 2.0 * u.x()).epsilon(1e-4));
}

TEST_CASE("sim.arm refuses non-finite commands and commands that would leave the joint limits") {
  // Tight limits around the start pose so that a short motion reaches one.
  Vector6d q0;
  {
    auto w0 = simtest::world();
    SimArm probe(simtest::context(SimArm::params(), {}, w0.get()));
    q0 = probe.joints();
  }
  softservo::Doubles lo, hi;
  for (int i = 0; i < 6; ++i) {
    lo.push_back(q0[i] * 180 / M_PI - 3.0);
    hi.push_back(q0[i] * 180 / M_PI + 3.0);
  }
  auto w2 = simtest::world();
  SimArm arm(simtest::context(SimArm::params(), {{"joint_min_deg", lo}, {"joint_max_deg", hi}}, w2.get()));
  Eigen::Vector2d u(std::nan(""), 0);
  auto st = arm.command(u, 0.004);
  CHECK_FALSE(st.is_ok());
  CHECK(st.message().find("non-finite") != std::string::npos);
  u << 0.1, 0.0;
  bool refused = false;
  Vector6d before;
  for (int k = 0; k < 2000 && !refused; ++k) {
    before = arm.joints();
    st = arm.command(u, 0.004);
    refused = !st.is_ok();
  }
  REQUIRE(refused);
  INFO(st.message());
  CHECK(st.message().find("limit") != std::string::npos);
  CHECK(arm.joints() == before);  // held
  CHECK(arm.joint_rates().isZero());
  CHECK(arm.stop().is_ok());
}

TEST_CASE("sim.arm scales joint rates to the joint speed limits") {
  auto w = simtest::world();
  SimArm arm(simtest::context(SimArm::params(), {{"joint_speed_deg", softservo::Doubles{1, 1, 1, 1, 1, 1}}}, w.get()));
  REQUIRE(arm.command(Eigen::Vector2d(0.2, 0.2), 0.004).is_ok());
  CHECK(arm.saturations() == 1);
  CHECK(arm.joint_rates().cwiseAbs().maxCoeff() <= M_PI / 180 * (1 + 1e-12));
}

namespace {

// Drives the arm along u until it refuses; returns the refusal's message
// ("" if it never refused within `steps`), and the worst motion against u
// seen before it (m: how far the tool went where nobody commanded).
std::string drive_until_refused(SimArm& arm, const Eigen::Vector2d& u, int steps, double& against) {
  Eigen::Vector2d x, xn;
  against = 0.0;
  for (int k = 0; k < steps; ++k) {
    arm.read(x);
    const auto st = arm.command(u, 0.004);
    if (!st.is_ok()) return st.message();
    arm.read(xn);
    against = std::max(against, -(xn - x).dot(u.normalized()));
  }
  return "";
}

}  // namespace

TEST_CASE("sim.arm stops on a fault when its tool cannot follow: out of reach, too fast for its joints") {
  // Out of reach: +x until the elbow is straight. Without the lag check the
  // damped pseudo-inverse kept the elbow straight and slid the tool down
  // its reach sphere: x went back while +x was commanded, for ever.
  const Eigen::Vector2d out(0.05, 0.0);
  auto w = simtest::world();
  SimArm arm(simtest::context(SimArm::params(), {}, w.get()));
  double against = 0.0;
  const std::string reach = drive_until_refused(arm, out, 20000, against);
  INFO(reach);
  REQUIRE_FALSE(reach.empty());
  CHECK(reach.find("cannot follow") != std::string::npos);
  CHECK(reach.find("singularity") != std::string::npos);
  CHECK(against < 0.005);             // what the tool did before the refusal stays within max_lag
  CHECK(arm.joint_rates().isZero());  // held
  CHECK(arm.lag().norm() == 0.0);     // and the command is where the tool is
  CHECK(arm.command(Eigen::Vector2d(-0.01, 0.0), 0.004).is_ok());  // back inside: it goes on

  // The same with the check off: the tool goes where nobody commanded.
  auto w_off = simtest::world();
  SimArm off(simtest::context(SimArm::params(), {{"max_lag", 0.0}, {"max_lag_deg", 0.0}}, w_off.get()));
  double off_against = 0.0;
  CHECK(drive_until_refused(off, out, 20000, off_against).empty());
  CHECK(off_against > 0.0);
  CHECK(off.lag().norm() > 0.05);

  // Too fast for its joints (1 deg/s each): the tool falls behind the command.
  auto w_slow = simtest::world();
  SimArm slow(
      simtest::context(SimArm::params(), {{"joint_speed_deg", softservo::Doubles{1, 1, 1, 1, 1, 1}}}, w_slow.get()));
  const std::string speed = drive_until_refused(slow, Eigen::Vector2d(0.05, 0.05), 2000, against);
  INFO(speed);
  CHECK(speed.find("joints' speed limits") != std::string::npos);
  CHECK(slow.saturations() > 0);
}

TEST_CASE("sim.rotary: angle in rad, limits refused, grasp turns about its axis") {
  auto w = simtest::world({{"object.clamped", std::string("none")}, {"object.grasps", softservo::Strings{"x-", "x+"}}});
  SimArm arm(simtest::context(SimArm::params(), {}, w.get()));
  SimRotary stage(simtest::context(SimRotary::params(), {{"max_deg", 10.0}}, w.get()));
  w->start();
  CHECK(w->total_dof() == 3);
  Eigen::VectorXd x(1);
  Eigen::VectorXd u(1);
  u << 0.5;
  for (int k = 0; k < 50; ++k) REQUIRE(stage.command(u, 0.004).is_ok());
  stage.read(x);
  CHECK(x[0] == doctest::Approx(0.1));
  REQUIRE(w->advance(0, 0.004).is_ok());
  // The held face turned by 0.1 rad about x through its centre.
  const int n = w->body().grasp_nodes(1).front();
  const Eigen::Vector3d c = w->body().grasp_center(1);
  const Eigen::Vector3d r0 = w->body().mesh().rest()[n] - c, r1 = w->body().position(n) - c;
  CHECK(std::atan2(r0.y() * r1.z() - r0.z() * r1.y(), r0.y() * r1.y() + r0.z() * r1.z()) == doctest::Approx(0.1));
  bool refused = false;
  for (int k = 0; k < 200 && !refused; ++k) refused = !stage.command(u, 0.004).is_ok();
  CHECK(refused);
  stage.read(x);
  CHECK(x[0] <= 10 * M_PI / 180 + 1e-12);
}

TEST_CASE("sim components need a sim.elastic world") {
  softservo::Context c = simtest::context(SimArm::params());
  CHECK_THROWS_WITH_AS(SimArm{c}, doctest::Contains("[world]"), softservo::Error);
}

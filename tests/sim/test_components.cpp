// sim.elastic built from parameters, sim.truth, sim.oracle, log columns.
#include "sim_test_util.hpp"

#include <doctest/doctest.h>

#include <cstring>

using namespace softservo::sim;

TEST_CASE("every parameter is documented; contract keys exist") {
  for (const auto* specs : {new auto(ElasticWorld::params()), new auto(SimArm::params()), new auto(SimRotary::params()),
                            new auto(SimTruth::params()), new auto(SimOracle::params())}) {
    for (const auto& s : *specs) {
      CAPTURE(s.name());
      CHECK_FALSE(s.doc().empty());
      if (s.default_value()) CHECK(s.check(*s.default_value()).empty());
    }
    delete specs;
  }
  const auto w = ElasticWorld::params();
  for (const char* key : {"object.young_modulus", "object.poisson_ratio", "camera.roll_deg", "camera.noise_px"}) {
    CAPTURE(key);
    CHECK(std::any_of(w.begin(), w.end(), [&](const softservo::ParamSpec& s) { return s.name() == key; }));
  }
}

TEST_CASE("sim.truth returns the exact projections; noise_px adds noise; hidden markers are invalid") {
  auto w = simtest::world();
  SimArm arm(simtest::context(SimArm::params(), {}, w.get()));
  SimTruth truth(simtest::context(SimTruth::params(), {}, w.get()));
  w->start();
  softservo::PointSet s;
  Eigen::VectorXd x(2);
  arm.read(x);
  truth.init(nullptr, {0.0, x}, s);
  REQUIRE(s.size() == 5);
  REQUIRE(truth.point_count() == 5);
  for (int i = 0; i < 5; ++i) {
    Eigen::Vector2d p;
    REQUIRE(w->camera().project(w->body().marker_position(i), p));
    CHECK((s.uv.segment<2>(2 * i) - p).norm() == 0.0);
    CHECK(s.valid[static_cast<std::size_t>(i)]);
  }
  w->hide_marker(1, 2);
  truth.track(nullptr, {0.0, x}, s);
  CHECK_FALSE(s.valid[1]);

  auto wn = simtest::world({{"camera.noise_px", 0.5}});
  SimTruth noisy(simtest::context(SimTruth::params(), {}, wn.get()));
  wn->start();
  softservo::PointSet a, b;
  noisy.init(nullptr, {0.0, x}, a);
  noisy.init(nullptr, {0.0, x}, b);
  double sum2 = 0;
  int n = 0;
  for (int k = 0; k < 400; ++k) {
    noisy.track(nullptr, {0.0, x}, b);
    for (int i = 0; i < 5; ++i) {
      Eigen::Vector2d p;
      wn->camera().project(wn->body().marker_position(i), p);
      sum2 += (b.uv.segment<2>(2 * i) - p).squaredNorm();
      n += 2;
    }
  }
  CHECK(std::sqrt(sum2 / n) == doctest::Approx(0.5).epsilon(0.05));
}

TEST_CASE("sim.oracle: the exact Jacobian, without disturbing the world") {
  auto w = simtest::world();
  SimArm arm(simtest::context(SimArm::params(), {}, w.get()));
  SimOracle oracle(simtest::context(SimOracle::params(), {{"points", softservo::Ints{2}}}, w.get(), 2));
  w->start();
  // Deform a little first.
  for (int k = 0; k < 50; ++k) {
    REQUIRE(arm.command(Eigen::Vector2d(0.02, 0.03), 0.004).is_ok());
    REQUIRE(w->advance(0, 0.004).is_ok());
  }
  const Eigen::VectorXd before = w->body().positions();
  Eigen::Vector2d x;
  arm.read(x);
  oracle.reset(Eigen::Vector2d::Zero(), x);
  const softservo::Matrix A = oracle.jacobian();
  CHECK(std::memcmp(before.data(), w->body().positions().data(), sizeof(double) * before.size()) == 0);
  // Compare with what moving the arm really does: δs ≈ A δx for a small move.
  Eigen::Vector2d s0, s1;
  REQUIRE(w->camera().project(w->body().marker_position(2), s0));
  const Eigen::Vector2d u(0.01, -0.015);
  Eigen::Vector2d x1;
  REQUIRE(arm.command(u, 0.004).is_ok());
  REQUIRE(w->advance(0, 0.004).is_ok());
  arm.read(x1);
  REQUIRE(w->camera().project(w->body().marker_position(2), s1));
  const Eigen::Vector2d predicted = A * (x1 - x);
  INFO("A = " << A);
  CHECK((predicted - (s1 - s0)).norm() < 0.02 * (s1 - s0).norm());
  CHECK(std::abs(A.determinant()) > 1e3);  // px/m: well conditioned for the default task
  // The world's next steps are the same with or without the oracle (it has its own solver).
  auto w2 = simtest::world();
  SimArm arm2(simtest::context(SimArm::params(), {}, w2.get()));
  w2->start();
  for (int k = 0; k < 50; ++k) {
    REQUIRE(arm2.command(Eigen::Vector2d(0.02, 0.03), 0.004).is_ok());
    REQUIRE(w2->advance(0, 0.004).is_ok());
  }
  REQUIRE(arm2.command(u, 0.004).is_ok());
  REQUIRE(w2->advance(0, 0.004).is_ok());
  CHECK(std::memcmp(w2->body().positions().data(), w->body().positions().data(), sizeof(double) * before.size()) == 0);
}

TEST_CASE("sim.oracle without points: Â = (∂η/∂s)(∂s/∂x) for any feature, held until ∂η/∂s arrives") {
  auto w = simtest::world();
  SimArm arm(simtest::context(SimArm::params(), {}, w.get()));
  SimOracle points(simtest::context(SimOracle::params(), {{"points", softservo::Ints{2}}}, w.get(), 2));
  SimOracle any(simtest::context(SimOracle::params(), {}, w.get(), 2));
  w->start();
  for (int k = 0; k < 50; ++k) {
    REQUIRE(arm.command(Eigen::Vector2d(0.02, 0.03), 0.004).is_ok());
    REQUIRE(w->advance(0, 0.004).is_ok());
  }
  Eigen::Vector2d x;
  arm.read(x);
  points.reset(Eigen::Vector2d::Zero(), x);
  any.reset(Eigen::Vector2d::Zero(), x);
  REQUIRE(any.log_columns() == std::vector<std::string>{"oracle_ok"});
  Eigen::VectorXd u = Eigen::VectorXd::Constant(2, 7.0), logged(1);
  // Before the first update there is no ∂η/∂s: the robot is held, Â is a placeholder.
  CHECK(any.exploring(u));
  CHECK(u.isZero());
  CHECK_FALSE(points.exploring(u));
  const int k = w->marker_count();
  // A point feature of marker 2 as the host stacks it: ∂η/∂s selects s's columns 4, 5.
  softservo::Matrix F = softservo::Matrix::Zero(2, 2 * k);
  F(0, 4) = F(1, 5) = 1.0;
  const Eigen::Vector2d z = Eigen::Vector2d::Zero();
  any.update(softservo::EstimatorInput{0.004, 0.004, z, x, z, z, F});
  CHECK_FALSE(any.exploring(u));
  any.log_values(logged);
  CHECK(logged(0) == 1.0);
  INFO("point mode " << points.jacobian() << "\nfeature mode " << any.jacobian());
  CHECK((any.jacobian() - points.jacobian()).norm() <= 1e-9 * points.jacobian().norm());
  // Any linear combination of the points, e.g. the midpoint of markers 1 and 3 (a distance feature).
  softservo::Matrix G = softservo::Matrix::Zero(2, 2 * k);
  G(0, 2) = G(0, 6) = G(1, 3) = G(1, 7) = 0.5;
  SimOracle p1(simtest::context(SimOracle::params(), {{"points", softservo::Ints{1}}}, w.get(), 2));
  SimOracle p3(simtest::context(SimOracle::params(), {{"points", softservo::Ints{3}}}, w.get(), 2));
  p1.reset(z, x);
  p3.reset(z, x);
  any.update(softservo::EstimatorInput{0.008, 0.004, z, x, z, z, G});
  CHECK((any.jacobian() - 0.5 * (p1.jacobian() + p3.jacobian())).norm() <= 1e-9 * p1.jacobian().norm());
  // A tracker that numbers the markers in its own order (here reversed): the
  // oracle finds which marker each tracked point is from the image.
  SimOracle reordered(simtest::context(SimOracle::params(), {}, w.get(), 2));
  reordered.reset(z, x);
  Eigen::VectorXd s(2 * k);
  for (int i = 0; i < k; ++i) {
    Eigen::Vector2d uv;
    REQUIRE(w->camera().project(w->body().marker_position(i), uv));
    s.segment<2>(2 * (k - 1 - i)) = uv;
  }
  softservo::Matrix H = softservo::Matrix::Zero(2, 2 * k);
  H(0, 2 * (k - 1 - 2)) = H(1, 2 * (k - 1 - 2) + 1) = 1.0;  // tracked point k−3 is marker 2
  reordered.update(softservo::EstimatorInput{0.004, 0.004, z, x, z, z, H, s});
  CHECK((reordered.jacobian() - points.jacobian()).norm() <= 1e-9 * points.jacobian().norm());
  // A ∂η/∂s that does not fit the markers keeps the last Â (never non-finite, never a wrong shape).
  const softservo::Matrix kept = any.jacobian();
  any.update(softservo::EstimatorInput{0.012, 0.004, z, x, z, z, softservo::Matrix::Zero(2, 4)});
  CHECK(any.jacobian() == kept);
}

TEST_CASE("sim.oracle refuses a task it cannot describe") {
  auto w = simtest::world();
  CHECK_THROWS_AS(SimOracle(simtest::context(SimOracle::params(), {{"points", softservo::Ints{2}}}, w.get(), 3)),
                  softservo::ConfigError);
  CHECK_THROWS_AS(SimOracle(simtest::context(SimOracle::params(), {{"points", softservo::Ints{9}}}, w.get(), 2)),
                  softservo::ConfigError);
  CHECK_THROWS_AS(SimOracle(simtest::context(SimOracle::params(), {{"markers", softservo::Ints{0, 9}}}, w.get(), 2)),
                  softservo::ConfigError);
  CHECK_THROWS_AS(
      SimOracle(simtest::context(SimOracle::params(), {{"points", softservo::Ints{2}}, {"markers", softservo::Ints{2}}},
                                 w.get(), 2)),
      softservo::ConfigError);
}

TEST_CASE("world log columns behind the flag") {
  auto quiet = simtest::world();
  CHECK(quiet->log_columns().empty());
  auto w = simtest::world({{"log", true}});
  SimArm arm(simtest::context(SimArm::params(), {}, w.get()));
  w->start();
  const auto cols = w->log_columns();
  REQUIRE(cols.size() == 8);
  CHECK(cols[5] == "sim_grasp0_fx");
  for (int k = 0; k < 20; ++k) {
    REQUIRE(arm.command(Eigen::Vector2d(0.02, 0.0), 0.004).is_ok());
    REQUIRE(w->advance(0, 0.004).is_ok());
  }
  Eigen::VectorXd v(static_cast<Eigen::Index>(cols.size()));
  w->log_values(v);
  CHECK(v[0] >= 1);    // Newton iterations
  CHECK(v[3] > 1e-3);  // max displacement: the push of 1.6 mm
  CHECK(v[5] < 0);     // the compressed sponge pushes the gripper back along -x
}

TEST_CASE("a two-robot setup (arm + rotary stage) from parameters") {
  auto w = simtest::world({{"object.clamped", std::string("none")}, {"object.grasps", softservo::Strings{"x-", "x+"}}});
  SimArm arm(simtest::context(SimArm::params(), {{"axes", softservo::Strings{"x", "y", "z"}}}, w.get()));
  SimRotary stage(simtest::context(SimRotary::params(), {}, w.get()));
  SimOracle oracle(simtest::context(SimOracle::params(), {{"points", softservo::Ints{1, 3}}}, w.get(), 4));
  CHECK_THROWS_AS(SimRotary(simtest::context(SimRotary::params(), {}, w.get())), softservo::Error);  // grasp 1 taken
  w->start();
  oracle.reset(Eigen::Vector4d::Zero(), Eigen::Vector4d::Zero());
  const auto& A = oracle.jacobian();
  CHECK(A.allFinite());
  CHECK(A.col(3).norm() > 1.0);  // turning the stage moves the markers (px/rad)
}

TEST_CASE("faults the world can make: stiffness and camera roll") {
  auto w = simtest::world();
  SimArm arm(simtest::context(SimArm::params(), {}, w.get()));
  w->start();
  for (int k = 0; k < 25; ++k) {
    REQUIRE(arm.command(Eigen::Vector2d(0.02, 0.0), 0.004).is_ok());
    REQUIRE(w->advance(0, 0.004).is_ok());
  }
  CHECK(w->supports_fault("stiffness"));
  CHECK(w->supports_fault("camera_roll"));
  CHECK_FALSE(w->supports_fault("kill_robot_server"));
  const Eigen::Vector3d f0 = w->body().grasp_force(0);
  REQUIRE(w->inject_fault("stiffness", 2.0));
  REQUIRE(w->advance(0, 0.004).is_ok());
  CHECK(w->body().grasp_force(0).x() == doctest::Approx(2 * f0.x()).epsilon(0.02));
  Eigen::Vector2d p0, p1;
  REQUIRE(w->camera().project(w->body().marker_position(4), p0));
  REQUIRE(w->inject_fault("camera_roll", 30.0));
  CHECK(w->config().camera.roll_deg == 30.0);
  REQUIRE(w->camera().project(w->body().marker_position(4), p1));
  const Eigen::Vector2d c(w->camera().config().cx, w->camera().config().cy);
  CHECK((p1 - c).norm() == doctest::Approx((p0 - c).norm()).epsilon(1e-9));  // a rotation about the principal point
  CHECK((p1 - p0).norm() > 1.0);
}

// The quasi-static solve under large deformation: compression of the sponge
// to half its length, large bending, and a step that cannot be solved.
#include "sim/body.hpp"
#include "sim/world.hpp"

#include <doctest/doctest.h>

#include <Eigen/Geometry>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>

using namespace softservo::sim;

namespace {

Eigen::Isometry3d push_x(double d) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation().x() = d;
  return T;
}

// Deformed volume (Σ V det F) and the smallest det F over the elements.
void volume_summary(const ElasticBody& body, double& volume, double& min_det) {
  volume = 0.0;
  min_det = std::numeric_limits<double>::infinity();
  auto& solver = const_cast<ElasticBody&>(body).solver();
  for (const auto& t : solver.tets()) {
    std::array<Eigen::Vector3d, 4> xe;
    for (int a = 0; a < 4; ++a) xe[a] = body.position(t.nodes[a]);
    const double J = deformation_gradient(t, xe).determinant();
    volume += t.volume * J;
    min_det = std::min(min_det, J);
  }
}

// Compresses the default sponge (100 mm long, grasped at x-, clamped at x+)
// to half its length in steps of `step` m, pushing it `sideways` m along y
// on the way (reached at 40 mm). Before the continuation solve, 1 mm steps
// failed at 54 mm straight and at 42 mm with 40 mm sideways, and the
// controller's 40 µm steps at 42 mm straight.
void compress_to_half(double step, double sideways) {
  WorldConfig wc;
  ElasticWorld w(wc);
  w.start();
  ElasticBody& body = w.body();
  const double L = body.config().size.x();
  double volume0 = 0, det0 = 0;
  volume_summary(body, volume0, det0);
  double last_energy = body.solver().energy(body.positions());
  double last_force = 0;
  const int steps = static_cast<int>(std::lround(0.5 * L / step));
  const auto t0 = std::chrono::steady_clock::now();
  int substeps = 0, continued = 0, snaps = 0;
  for (int k = 1; k <= steps; ++k) {
    const double d = 0.5 * L * k / steps;
    Eigen::Isometry3d T = push_x(d);
    T.translation().y() = sideways * std::min(1.0, d / 0.04);
    body.set_grasp_motion(0, T);
    const SolveStats st = body.solve();
    CAPTURE(d);
    REQUIRE_MESSAGE(st.converged, (st.failure ? st.failure : ""));
    substeps += st.substeps;
    continued += st.substeps > 1;
    const double W = body.solver().energy(body.positions());
    // Pushing further stores more energy, except where the straight shape
    // becomes unstable and the block buckles (snaps to a bent equilibrium of
    // lower energy: once, near 42 mm).
    if (sideways == 0 && !(W > last_energy)) ++snaps;
    last_energy = W;
    const double fx = -body.grasp_force(0).x();  // the sponge pushes the gripper back (−x)
    CHECK(fx > 0);
    last_force = fx;
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  double volume = 0, min_det = 0;
  volume_summary(body, volume, min_det);
  std::printf(
      "compression to 50 %% in %g mm steps, %g mm sideways: %d steps (%d walked by continuation, %d "
      "sub-steps, %d buckling snap) in %.2f s; volume %.3f of rest, min det F %.3f, push-back %.2f N, energy %.4f J\n",
      step * 1e3, sideways * 1e3, steps, continued, substeps, snaps, seconds, volume / volume0, min_det, last_force,
      last_energy);
  // Every element keeps a positive volume, and the compressible foam
  // (ν = 0.3) lost volume without vanishing; the end state is an equilibrium.
  CHECK(min_det > 0);
  CHECK(volume < volume0);
  CHECK(volume > 0.3 * volume0);
  CHECK(body.last_stats().residual <= body.solver().absolute_tolerance());
  CHECK(snaps <= 1);
  CHECK(body.solver().is_stable(body.positions()));  // a stable equilibrium, not a saddle
}

}  // namespace

TEST_CASE("compressing the sponge to 50 % of its length converges, and the result is sane") {
  SUBCASE("1 mm steps, 40 mm sideways") { compress_to_half(0.001, 0.04); }
  SUBCASE("the controller's 40 um steps, straight") { compress_to_half(0.00004, 0.0); }
}

TEST_CASE("a 30 mm push in one step is walked by continuation to the same equilibrium as small steps") {
  WorldConfig wc;
  ElasticWorld a(wc), b(wc);
  a.start();
  b.start();
  for (int k = 1; k <= 15; ++k) {
    a.body().set_grasp_motion(0, push_x(0.002 * k));
    REQUIRE(a.body().solve().converged);
  }
  b.body().set_grasp_motion(0, push_x(0.030));
  const SolveStats st = b.body().solve();
  REQUIRE_MESSAGE(st.converged, (st.failure ? st.failure : ""));
  const double diff = (a.body().positions() - b.body().positions()).cwiseAbs().maxCoeff();
  std::printf("30 mm in one step: %d sub-steps, %d iterations; max node difference to 15 small steps %.2e m\n",
              st.substeps, st.iterations, diff);
  CHECK(diff < 1e-6);
}

TEST_CASE("large bending: the sponge's free end lifted and turned by 90 degrees converges") {
  WorldConfig wc;
  ElasticWorld w(wc);
  w.start();
  const Eigen::Vector3d c = w.body().grasp_center(0);
  const Eigen::Isometry3d T = Eigen::Translation3d(Eigen::Vector3d(0.02, 0, 0.03)) * Eigen::Translation3d(c) *
                              Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY()) * Eigen::Translation3d(-c);
  w.body().set_grasp_motion(0, T);
  const SolveStats st = w.body().solve();
  std::printf("90 degree bend in one step: %s, %d sub-steps, %d iterations\n", st.converged ? "converged" : "failed",
              st.substeps, st.iterations);
  REQUIRE_MESSAGE(st.converged, (st.failure ? st.failure : ""));
  double volume = 0, min_det = 0;
  volume_summary(w.body(), volume, min_det);
  CHECK(min_det > 0);
}

TEST_CASE("a step that cannot be solved is a clear fault, and the body stays at its last equilibrium") {
  SUBCASE("a non-finite grasp motion") {
    WorldConfig wc;
    ElasticWorld w(wc);
    w.start();
    const Eigen::VectorXd before = w.body().positions();
    Eigen::Isometry3d T = push_x(std::nan(""));
    w.body().set_grasp_motion(0, T);
    const SolveStats st = w.body().solve();
    CHECK_FALSE(st.converged);
    REQUIRE(st.failure != nullptr);
    CHECK(std::string(st.failure).find("not finite") != std::string::npos);
    CHECK(w.body().positions() == before);
  }
  SUBCASE("a 30 mm push with a budget of one Newton iteration per sub-step, through the host's advance()") {
    WorldConfig wc;
    wc.body.solver.max_iterations = 1;
    ElasticWorld w(wc);
    w.start();
    const Eigen::VectorXd before = w.body().positions();
    struct Pusher : GraspDriver {
      int grasp_index() const override { return 0; }
      int driver_dof() const override { return 0; }
      Eigen::Isometry3d grasp_motion(const double*) const override { return push_x(0.03); }
    } pusher;
    w.attach(&pusher);
    const auto t0 = std::chrono::steady_clock::now();
    const softservo::Status s = w.advance(0.0, 0.004);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("unsolvable step (%.2f s): %s\n", seconds, s.message().c_str());
    CHECK_FALSE(s.is_ok());
    CHECK(s.message().find("quasi-static step did not converge") != std::string::npos);
    CHECK(s.message().find("continuation") != std::string::npos);
    CHECK(w.body().last_stats().reached < 1.0);
    CHECK(w.body().positions() == before);
    w.detach(&pusher);
  }
}

// A long soft beam (foam 300 × 30 × 30 mm, quadratic tetrahedra,
// markers along the top): it sags under its own weight and is bent into a
// quarter circle by turning its grasped end by 90° in one step.
TEST_CASE("a long soft foam beam: gravity sag near qL^4/8EI, and a quarter-circle bend in one step") {
  WorldConfig wc;
  auto& b = wc.body;
  b.size = {0.30, 0.03, 0.03};
  b.origin = {0.30, -0.015, 0.20};
  b.cells = {10, 1, 1};  // 30 mm quadratic cells: one through the thickness bends correctly
  b.element = ElementType::Tet10;
  b.clamped = Face::XMinus;
  b.grasps = {Face::XPlus};
  b.grasp_depth = 0.015;
  b.markers.clear();
  for (int i = 1; i <= 9; ++i) b.markers.push_back({Face::ZPlus, 0.1 * i, 0.5});
  ElasticWorld w(wc);
  // The sag with the far end free: the same beam with the grasp released.
  {
    WorldConfig free_end = wc;
    free_end.body.grasps.clear();
    ElasticWorld f(free_end);
    const auto t0 = std::chrono::steady_clock::now();
    f.start();
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double q = b.density * 9.81 * b.size.y() * b.size.z(), I = std::pow(b.size.y(), 4) / 12;
    const double theory = q * std::pow(b.size.x(), 4) / (8 * b.young_modulus * I);
    const auto tip = f.body().mesh().select(Face::XPlus, 0.0);
    double sag = 0;
    for (int n : tip) sag -= f.body().position(n).z() - f.body().mesh().rest()[n].z();
    sag /= static_cast<double>(tip.size());
    std::printf("foam beam sag: %.2f mm (linear theory %.2f mm), %d unknowns, %d sub-steps, %.2f s\n", 1e3 * sag,
                1e3 * theory, f.body().solver().free_dofs(), f.body().last_stats().substeps, seconds);
    // Large enough (13 % of the length) for the geometric nonlinearity to
    // show: the arc is shorter vertically than the linear theory says.
    CHECK(sag > 0.85 * theory);
    CHECK(sag < 1.02 * theory);
  }
  w.start();
  const double R = b.size.x() / (M_PI / 2);
  const Eigen::Vector3d c = w.body().grasp_center(0);
  const Eigen::Vector3d clamp_mid = b.origin + Eigen::Vector3d(0, 0.5 * b.size.y(), 0.5 * b.size.z());
  const Eigen::Vector3d target = clamp_mid + Eigen::Vector3d(R, 0, R);
  const Eigen::Isometry3d T =
      Eigen::Translation3d(target) * Eigen::AngleAxisd(-M_PI / 2, Eigen::Vector3d::UnitY()) * Eigen::Translation3d(-c);
  w.body().set_grasp_motion(0, T);
  const auto t0 = std::chrono::steady_clock::now();
  const SolveStats st = w.body().solve();
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("foam beam, quarter-circle bend in one step: %s, %d sub-steps, %d iterations, %.2f s\n",
              st.converged ? "converged" : "failed", st.substeps, st.iterations, seconds);
  REQUIRE_MESSAGE(st.converged, (st.failure ? st.failure : ""));
  // The markers climb along the arc, each near the circle of radius R − h/2
  // (the top face is the inside of an upward bend).
  double last_z = -1e9, worst = 0;
  const Eigen::Vector3d centre = clamp_mid + Eigen::Vector3d(0, 0, R);
  for (int i = 0; i < w.marker_count(); ++i) {
    const Eigen::Vector3d p = w.body().marker_position(i);
    CHECK(p.z() > last_z);
    last_z = p.z();
    const double r = std::hypot(p.x() - centre.x(), p.z() - centre.z());
    worst = std::max(worst, std::abs(r - (R - 0.5 * b.size.z())));
  }
  std::printf("foam beam markers: worst distance to the arc R - h/2 = %.1f mm: %.2f mm\n", 1e3 * (R - 0.5 * b.size.z()),
              1e3 * worst);
  CHECK(worst < 0.1 * R);
}

// Mechanics of the elastic body: cantilever vs Euler–Bernoulli, patch test,
// elastic release, determinism.
#include "sim/body.hpp"
#include "sim/rest_elements.hpp"
#include "sim/solver.hpp"
#include "sim_test_util.hpp"

#include <doctest/doctest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>

using namespace softservo::sim;

TEST_CASE("Lamé constants from E and nu") {
  const Lame l = Lame::from_young_poisson(1e5, 0.25);
  CHECK(l.mu == doctest::Approx(4e4));
  CHECK(l.lambda == doctest::Approx(4e4));
}

TEST_CASE("element gradient and stiffness agree with finite differences of the energy") {
  std::array<Eigen::Vector3d, 4> X{Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 1, 0),
                                   Eigen::Vector3d(0, 0, 1)};
  const TetRest t = TetRest::make({0, 1, 2, 3}, X);
  CHECK(t.volume == doctest::Approx(1.0 / 6));
  const Lame m = Lame::from_young_poisson(1e3, 0.3);
  std::array<Eigen::Vector3d, 4> x = X;
  x[1] += Eigen::Vector3d(0.1, 0.05, -0.02);
  x[2] += Eigen::Vector3d(-0.03, 0.12, 0.04);
  x[3] += Eigen::Vector3d(0.02, -0.05, -0.1);
  Eigen::Matrix<double, 3, 4> f;
  Eigen::Matrix<double, 12, 12> K;
  REQUIRE(neo_hookean_element(m, t, deformation_gradient(t, x), f, &K));
  const double h = 1e-6;
  for (int a = 0; a < 4; ++a)
    for (int i = 0; i < 3; ++i) {
      auto xp = x, xm = x;
      xp[a][i] += h;
      xm[a][i] -= h;
      const double fd = (neo_hookean_energy(m, t, deformation_gradient(t, xp)) -
                         neo_hookean_energy(m, t, deformation_gradient(t, xm))) /
                        (2 * h);
      CHECK(f(i, a) == doctest::Approx(fd).epsilon(1e-6));
      Eigen::Matrix<double, 3, 4> fp, fm;
      neo_hookean_element(m, t, deformation_gradient(t, xp), fp, nullptr);
      neo_hookean_element(m, t, deformation_gradient(t, xm), fm, nullptr);
      for (int b = 0; b < 4; ++b)
        for (int j = 0; j < 3; ++j)
          CHECK(K(3 * b + j, 3 * a + i) == doctest::Approx((fp(j, b) - fm(j, b)) / (2 * h)).epsilon(1e-5));
    }
  CHECK(K.isApprox(K.transpose(), 1e-12));
}

// Linear tetrahedra are stiff in bending (shear locking): the error falls
// roughly as the square of the cell size. 1 mm cells (10 through the
// thickness) are the coarsest mesh that is safely within 5%.
TEST_CASE("cantilever bar: tip deflection within 5% of PL^3/3EI") {
  const double L = 0.1, h = 0.01, E = 1e6, nu = 0.3;
  const double I = h * h * h * h / 12.0;
  const double P = 3 * E * I * (1e-3 * L) / (L * L * L);  // tip deflection ~ L/1000: linear regime
  const double theory = P * L * L * L / (3 * E * I);
  double err_coarse = 0, err_fine = 0;
  {
    const double w = simtest::cantilever_tip({40, 2, 2}, L, h, E, nu, P);
    err_coarse = std::abs(w - theory) / theory;
  }
  {
    const double w = simtest::cantilever_tip({100, 10, 10}, L, h, E, nu, P);
    err_fine = std::abs(w - theory) / theory;
    std::printf("cantilever %gx%gx%g m, 100x10x10 cells: tip %.6e m, theory %.6e m, error %.2f%% (40x2x2: %.2f%%)\n", L,
                h, h, w, theory, 100 * err_fine, 100 * err_coarse);
  }
  CHECK(err_fine < 0.05);
  // Refinement helps: linear tets are too stiff in bending on coarse meshes.
  CHECK(err_fine < err_coarse);
}

TEST_CASE("patch test: affine boundary motion gives a uniform strain (to 1e-8)") {
  BlockMesh mesh(Eigen::Vector3d::Zero(), Eigen::Vector3d(0.1, 0.06, 0.03), {5, 4, 3});
  std::vector<TetRest> tets = rest_elements<TetRest>(mesh, mesh.tets());
  const int N = mesh.node_count();
  std::vector<char> constrained(static_cast<std::size_t>(N), 0);
  for (const auto& q : mesh.boundary())
    for (int n : q.nodes) constrained[static_cast<std::size_t>(n)] = 1;
  Eigen::Matrix3d F0;
  F0 << 1.05, 0.02, 0.0, -0.01, 0.97, 0.015, 0.0, 0.01, 1.02;  // 5% stretch with shear: nonlinear regime
  SolverOptions opt;
  opt.tolerance = 1e-13;
  opt.tangent = Tangent::Always;
  const double E = 1e5;
  QuasiStaticSolver solver(tets, Lame::from_young_poisson(E, 0.3), N, constrained, opt, E * 0.01 * 0.01);
  Eigen::VectorXd x(3 * N), f = Eigen::VectorXd::Zero(3 * N);
  for (int n = 0; n < N; ++n)
    x.segment<3>(3 * n) =
        constrained[static_cast<std::size_t>(n)] ? Eigen::Vector3d(F0 * mesh.rest()[n]) : mesh.rest()[n];
  const SolveStats st = solver.solve(x, f);
  REQUIRE(st.converged);
  const Eigen::Matrix3d E0 = 0.5 * (F0.transpose() * F0 - Eigen::Matrix3d::Identity());
  double worst = 0;
  for (const auto& t : tets) {
    std::array<Eigen::Vector3d, 4> xe;
    for (int a = 0; a < 4; ++a) xe[a] = x.segment<3>(3 * t.nodes[a]);
    const Eigen::Matrix3d F = deformation_gradient(t, xe);
    const Eigen::Matrix3d Es = 0.5 * (F.transpose() * F - Eigen::Matrix3d::Identity());
    worst = std::max(worst, (Es - E0).cwiseAbs().maxCoeff());
  }
  std::printf("patch test: max |E - E0| = %.3e over %zu tets (%d Newton iterations)\n", worst, tets.size(),
              st.iterations);
  CHECK(worst < 1e-8);
}

TEST_CASE("release: moving the grasp back returns every node to rest (1e-6 of block size)") {
  for (double g : {0.0, -9.81}) {
    CAPTURE(g);
    WorldConfig wc;
    wc.body.gravity = {0, 0, g};
    ElasticWorld w(wc);
    w.start();
    const Eigen::VectorXd x0 = w.body().positions();
    if (g == 0) {
      double mx, mean;
      w.body().displacement_summary(mx, mean);
      CHECK(mx < 1e-12);
    }
    const Eigen::Vector3d c = w.body().grasp_center(0);
    const int steps = 40;
    auto motion = [&](double s) {
      return Eigen::Isometry3d(Eigen::Translation3d(Eigen::Vector3d(0.015, -0.012, 0.006) * s) *
                               Eigen::Translation3d(c) * Eigen::AngleAxisd(0.2 * s, Eigen::Vector3d::UnitZ()) *
                               Eigen::Translation3d(-c));
    };
    for (int k = 1; k <= steps; ++k) {
      w.body().set_grasp_motion(0, motion(double(k) / steps));
      REQUIRE(w.body().solve().converged);
    }
    double mx, mean;
    w.body().displacement_summary(mx, mean);
    CHECK(mx > 0.01);  // it really deformed
    for (int k = steps - 1; k >= 0; --k) {
      w.body().set_grasp_motion(0, motion(double(k) / steps));
      REQUIRE(w.body().solve().converged);
    }
    const double err = (w.body().positions() - x0).cwiseAbs().maxCoeff();
    std::printf("release (gravity %g): max node error %.3e m (block %.3f m)\n", g, err,
                w.body().config().size.maxCoeff());
    CHECK(err < 1e-6 * w.body().config().size.maxCoeff());
  }
}

TEST_CASE("the solve is deterministic: same inputs, same bits") {
  auto run = [](Eigen::VectorXd& out, cv::Mat& img) {
    ElasticWorld w(WorldConfig{}, 7);
    w.start();
    for (int k = 1; k <= 30; ++k) {
      Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
      T.translation() = Eigen::Vector3d(0.0004 * k, -0.0003 * k, 0.0001 * std::sin(0.3 * k));
      w.body().set_grasp_motion(0, T);
      REQUIRE(w.body().solve().converged);
    }
    out = w.body().positions();
    w.render(img);
  };
  Eigen::VectorXd a, b;
  cv::Mat ia, ib;
  run(a, ia);
  run(b, ib);
  REQUIRE(a.size() == b.size());
  CHECK(std::memcmp(a.data(), b.data(), sizeof(double) * static_cast<std::size_t>(a.size())) == 0);
  REQUIRE(ia.total() == ib.total());
  CHECK(std::memcmp(ia.data, ib.data, ia.total() * ia.elemSize()) == 0);
}

TEST_CASE("Young's modulus scales the forces, not the shape, without gravity") {
  Eigen::Vector3d f[2];
  Eigen::VectorXd x[2];
  for (int i = 0; i < 2; ++i) {
    WorldConfig wc;
    wc.body.gravity.setZero();
    wc.body.young_modulus = i == 0 ? 1e5 : 2e5;
    ElasticWorld w(wc);
    w.start();
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translation() = Eigen::Vector3d(0.01, 0.005, 0);
    w.body().set_grasp_motion(0, T);
    REQUIRE(w.body().solve().converged);
    f[i] = w.body().grasp_force(0);
    x[i] = w.body().positions();
  }
  CHECK((x[0] - x[1]).cwiseAbs().maxCoeff() < 1e-9);
  CHECK((2 * f[0] - f[1]).norm() < 1e-6 * f[1].norm());
  CHECK(f[0].x() < 0);  // compressing the sponge pushes back on the gripper
}

TEST_CASE("bad object configurations are refused with a reason") {
  WorldConfig wc;
  wc.body.clamped = Face::XMinus;  // the grasp is on x- too
  CHECK_THROWS_WITH_AS(ElasticWorld{wc}, doctest::Contains("overlaps"), softservo::ConfigError);
  WorldConfig free;
  free.body.clamped.reset();
  free.body.grasps.clear();
  CHECK_THROWS_WITH_AS(ElasticWorld{free}, doctest::Contains("float"), softservo::ConfigError);
}

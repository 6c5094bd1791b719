// Quadratic tetrahedra: element derivatives, patch test, cantilever on a
// coarse mesh against Euler–Bernoulli, and a tet10 world end to end.
#include "sim/body.hpp"
#include "sim/rest_elements.hpp"
#include "sim/tet10.hpp"
#include "sim/world.hpp"
#include "sim_test_util.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <cstdio>

using namespace softservo::sim;

TEST_CASE("tet10: shape functions, load shares and the element gradient and tangent vs finite differences") {
  const std::array<Eigen::Vector3d, 4> X{Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 0.1, 0),
                                         Eigen::Vector3d(0.2, 1, 0), Eigen::Vector3d(0.1, 0.2, 1)};
  const Tet10Rest t = Tet10Rest::make({0, 1, 2, 3, 4, 5, 6, 7, 8, 9}, X);
  const auto N = tet10_shape(Eigen::Vector4d(0.1, 0.2, 0.3, 0.4));
  CHECK(N.sum() == doctest::Approx(1.0));
  double shares = 0;
  for (double s : tet10_load_shares()) shares += s;
  CHECK(shares == doctest::Approx(1.0));
  CHECK(tet10_load_shares()[0] == doctest::Approx(-1.0 / 20));
  CHECK(tet10_load_shares()[4] == doctest::Approx(1.0 / 5));
  // Current positions: a smooth nonlinear map of the rest nodes.
  std::array<Eigen::Vector3d, 10> x;
  for (int a = 0; a < 4; ++a) x[a] = X[a];
  for (int e = 0; e < 6; ++e) x[4 + e] = 0.5 * (X[kTet10Edges[e][0]] + X[kTet10Edges[e][1]]);
  for (auto& p : x) p += Eigen::Vector3d(0.05 * p.y() * p.y(), -0.03 * p.x() * p.z(), 0.04 * p.x() + 0.02 * p.y());
  const Lame m = Lame::from_young_poisson(1e3, 0.3);
  Eigen::Matrix<double, 3, 10> f;
  Eigen::Matrix<double, 30, 30> K;
  REQUIRE(tet10_element(m, t, x, f, &K));
  const double h = 1e-6;
  double worst_f = 0, worst_k = 0;
  for (int a = 0; a < 10; ++a)
    for (int i = 0; i < 3; ++i) {
      auto xp = x, xm = x;
      xp[a][i] += h;
      xm[a][i] -= h;
      const double fd = (tet10_energy(m, t, xp) - tet10_energy(m, t, xm)) / (2 * h);
      worst_f = std::max(worst_f, std::abs(f(i, a) - fd) / f.cwiseAbs().maxCoeff());
      Eigen::Matrix<double, 3, 10> fp, fm;
      tet10_element(m, t, xp, fp, nullptr);
      tet10_element(m, t, xm, fm, nullptr);
      for (int b = 0; b < 10; ++b)
        for (int j = 0; j < 3; ++j)
          worst_k = std::max(
              worst_k, std::abs(K(3 * b + j, 3 * a + i) - (fp(j, b) - fm(j, b)) / (2 * h)) / K.cwiseAbs().maxCoeff());
    }
  std::printf("tet10 element vs finite differences: gradient %.1e, tangent %.1e (relative to the largest entry)\n",
              worst_f, worst_k);
  CHECK(worst_f < 1e-7);
  CHECK(worst_k < 1e-7);
  CHECK(K.isApprox(K.transpose(), 1e-12));
}

TEST_CASE("tet10 patch test: an affine boundary motion is reproduced exactly inside (all nodes, all points)") {
  const Eigen::Vector3d origin(0.01, -0.02, 0.03);
  BodyConfig c;
  c.origin = origin;
  c.size = {0.1, 0.06, 0.03};
  c.cells = {4, 3, 2};
  c.element = ElementType::Tet10;
  c.density = 0;
  c.gravity.setZero();
  c.clamped.reset();
  c.grasps.clear();
  c.markers.clear();
  const BlockMesh mesh(c.origin, c.size, c.cells, c.element);
  std::vector<Tet10Rest> tets = rest_elements<Tet10Rest>(mesh, mesh.tets10());
  const int N = mesh.node_count();
  // Boundary: every node (corner or mid-edge) on the block's surface.
  std::vector<char> constrained(static_cast<std::size_t>(N), 0);
  for (int f = 0; f < kFaceCount; ++f)
    for (int n : mesh.select(static_cast<Face>(f), 0.0)) constrained[static_cast<std::size_t>(n)] = 1;
  int interior = 0, interior_mid = 0;
  for (int n = 0; n < N; ++n)
    if (!constrained[static_cast<std::size_t>(n)]) {
      ++interior;
      interior_mid += n >= mesh.corner_node_count();
    }
  REQUIRE(interior_mid > 0);
  Eigen::Matrix3d F0;
  F0 << 1.05, 0.02, 0.0, -0.01, 0.97, 0.015, 0.0, 0.01, 1.02;
  const Eigen::Vector3d t0(0.003, -0.002, 0.001);
  SolverOptions opt;
  opt.tolerance = 1e-13;
  opt.tangent = Tangent::Always;
  const double E = 1e5;
  QuasiStaticSolver solver(tets, Lame::from_young_poisson(E, 0.3), N, constrained, opt, E * 0.015 * 0.015);
  Eigen::VectorXd x(3 * N), f = Eigen::VectorXd::Zero(3 * N);
  for (int n = 0; n < N; ++n)
    x.segment<3>(3 * n) =
        constrained[static_cast<std::size_t>(n)] ? Eigen::Vector3d(F0 * mesh.rest()[n] + t0) : mesh.rest()[n];
  const SolveStats st = solver.solve(x, f);
  REQUIRE(st.converged);
  double worst_x = 0;
  for (int n = 0; n < N; ++n)
    worst_x = std::max(worst_x, (x.segment<3>(3 * n) - (F0 * mesh.rest()[n] + t0)).cwiseAbs().maxCoeff());
  std::printf("tet10 patch test: %d interior nodes (%d mid-edge), max |x - (F0 X + t)| = %.2e m, %d iterations\n",
              interior, interior_mid, worst_x, st.iterations);
  CHECK(worst_x < 1e-12);
}

// Euler–Bernoulli: δ = PL³/3EI. The tet4 check (test_mechanics) needs
// 100 × 10 × 10 cells (36 300 unknowns) for 4.2 %.
TEST_CASE("tet10 cantilever: within 5% of PL^3/3EI on a coarse mesh with at least 4x fewer unknowns than tet4") {
  const double L = 0.1, h = 0.01, E = 1e6, nu = 0.3;
  const double I = h * h * h * h / 12.0;
  const double P = 3 * E * I * (1e-3 * L) / (L * L * L);
  const double theory = P * L * L * L / (3 * E * I);
  const BlockMesh tet4_fine(Eigen::Vector3d::Zero(), Eigen::Vector3d(L, h, h), {100, 10, 10});
  const int tet4_dofs = 3 * (tet4_fine.node_count() - 11 * 11);
  struct Case {
    std::array<int, 3> cells;
    bool checked;
  };
  for (const Case& k : {Case{{10, 1, 1}, true}, Case{{20, 2, 2}, true}}) {
    int dofs = 0;
    double seconds = 0;
    const double w = simtest::cantilever_tip(k.cells, L, h, E, nu, P, ElementType::Tet10, &dofs, &seconds);
    const double err = std::abs(w - theory) / theory;
    std::printf(
        "tet10 cantilever %dx%dx%d cells: %d unknowns (tet4 100x10x10: %d, %.1fx more), tip %.6e m, "
        "theory %.6e m, error %.2f%%, solve %.3f s\n",
        k.cells[0], k.cells[1], k.cells[2], dofs, tet4_dofs, double(tet4_dofs) / dofs, w, theory, 100 * err, seconds);
    if (k.checked) {
      CHECK(err < 0.05);
      CHECK(4 * dofs <= tet4_dofs);
    }
  }
}

TEST_CASE("a tet10 world: markers on the curved surface, grasps with their mid-edge nodes, render and solve") {
  WorldConfig wc;
  wc.body.element = ElementType::Tet10;
  wc.body.cells = {4, 3, 2};
  ElasticWorld w(wc);
  w.start();
  const ElasticBody& body = w.body();
  // The grasped face's mid-edge nodes are grasped too.
  int mid = 0;
  for (int n : body.grasp_nodes(0)) mid += n >= body.mesh().corner_node_count();
  CHECK(mid > 0);
  for (int i = 0; i < body.marker_count(); ++i) {
    CHECK(body.marker(i).count == 6);
    CHECK((body.marker_position(i) - body.marker(i).rest).norm() < 0.01);  // sag only
  }
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(0.01, 0.005, 0.004);
  w.body().set_grasp_motion(0, T);
  REQUIRE(w.body().solve().converged);
  for (int n : body.grasp_nodes(0)) CHECK((body.position(n) - (T * body.mesh().rest()[n])).norm() < 1e-12);
  cv::Mat img;
  w.render(img);
  CHECK(img.rows == wc.camera.height);
  Eigen::VectorXd uv(2 * w.marker_count());
  std::vector<std::uint8_t> valid(static_cast<std::size_t>(w.marker_count()));
  w.project_markers(uv, valid);
  for (auto v : valid) CHECK(v == 1);
}

TEST_CASE("object.element is a checked setting") {
  CHECK(simtest::world({{"object.element", std::string("tet10")}, {"object.cells", softservo::Ints{4, 3, 2}}})
            ->body()
            .mesh()
            .element() == ElementType::Tet10);
  CHECK_THROWS(simtest::world({{"object.element", std::string("tet8")}}));
}

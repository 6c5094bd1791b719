// The Woodbury correction of a kept factorisation for a changed contact set
// (sim/contact_update.hpp): a solve through the corrected factorisation of
// K0 equals a solve through a fresh factorisation of K0 ± k on the changed
// diagonals, for active sets that grow, shrink and return, of sizes 0, 1 and
// many; past its capacity it declines, and the caller refactorises. In the
// solver it changes the cost, not the equilibria: a plate peeled off the
// table reaches the same shapes with and without it, in fewer refactorisations.
#include "sim_test_util.hpp"

#include "sim/body.hpp"
#include "sim/contact_update.hpp"

#include <doctest/doctest.h>

#include <random>
#include <vector>

using namespace softservo::sim;

namespace {

using SpMat = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;
constexpr double kSpring = 1e4;  // stiff against the "elastic" part, as the table's penalty is

// A grid Laplacian of 3-dof nodes (n = 3·nx·ny) with a few couplings between
// the x and z dofs of diagonal neighbours (norm 5), shifted by 20 on the
// diagonal (so positive definite), plus k on the diagonals flagged in
// active: a stand-in for the elastic tangent plus the table's. Upper triangle.
SpMat tangent(int nx, int ny, const std::vector<char>& active) {
  const int nodes = nx * ny, n = 3 * nodes;
  std::vector<Eigen::Triplet<double, int>> t;
  auto couple = [&](int a, int b, double w) {
    for (int i = 0; i < 3; ++i) {
      const int r = std::min(3 * a + i, 3 * b + i), c = std::max(3 * a + i, 3 * b + i);
      t.emplace_back(r, c, -w);
      t.emplace_back(3 * a + i, 3 * a + i, w);
      t.emplace_back(3 * b + i, 3 * b + i, w);
    }
  };
  for (int y = 0; y < ny; ++y)
    for (int x = 0; x < nx; ++x) {
      const int a = y * nx + x;
      if (x + 1 < nx) couple(a, a + 1, 100.0 + 7 * x);
      if (y + 1 < ny) couple(a, a + nx, 80.0 + 3 * y);
      if (x + 1 < nx && y + 1 < ny) {  // an off-axis coupling between x and z of neighbours
        t.emplace_back(3 * a, 3 * (a + nx + 1) + 2, 5.0);
      }
    }
  for (int d = 0; d < n; ++d) t.emplace_back(d, d, 20.0 + (active[static_cast<std::size_t>(d)] ? kSpring : 0.0));
  SpMat K(n, n);
  K.setFromTriplets(t.begin(), t.end());
  K.makeCompressed();
  return K;
}

// Flags the z dofs (every third) of the nodes in [first, last).
void touch(std::vector<char>& active, int first, int last, char on) {
  for (int node = first; node < last; ++node) active[static_cast<std::size_t>(3 * node + 2)] = on;
}

// max |a − b| / max |b|.
double relative(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return (a - b).cwiseAbs().maxCoeff() / b.cwiseAbs().maxCoeff();
}

struct Fixture {
  int nx = 12, ny = 6, n = 3 * nx * ny;
  std::vector<char> factor_active = std::vector<char>(static_cast<std::size_t>(n), 0);
  ContactUpdate::Factor factor;
  ContactUpdate update;
  Eigen::VectorXd b;

  explicit Fixture(int capacity) {
    touch(factor_active, 0, 20, 1);  // the first 20 nodes touch at the refactorisation
    const SpMat K0 = tangent(nx, ny, factor_active);
    factor.analyzePattern(K0);
    factor.factorize(K0);
    REQUIRE(factor.info() == Eigen::Success);
    update.reserve(n, capacity);
    update.refactored(kSpring, factor_active);
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    b.resize(n);
    for (int i = 0; i < n; ++i) b[i] = u(rng);
  }

  // The corrected solve against a fresh factorisation of the active set's tangent.
  double error(const std::vector<char>& active) {
    REQUIRE(update.update(active, factor));
    Eigen::VectorXd y = factor.solve(b);
    update.correct(y);
    const SpMat K = tangent(nx, ny, active);
    ContactUpdate::Factor fresh;
    fresh.compute(K);
    REQUIRE(fresh.info() == Eigen::Success);
    const Eigen::VectorXd expected = fresh.solve(b);
    return relative(y, expected);
  }
};

}  // namespace

TEST_CASE("the corrected solve equals a fresh factorisation's as nodes touch, leave and return") {
  Fixture f(64);
  std::vector<char> active = f.factor_active;

  // Size 0: the refactorisation's own set.
  CHECK(f.error(active) < 1e-10);
  CHECK(f.update.rank() == 0);
  CHECK_FALSE(f.update.changed());

  // Size 1: one node begins to touch.
  touch(active, 20, 21, 1);
  CHECK(f.error(active) < 1e-10);
  CHECK(f.update.rank() == 1);
  CHECK(f.update.changed());

  // The same set again: nothing to refactor of the small system.
  CHECK(f.error(active) < 1e-10);
  CHECK_FALSE(f.update.changed());

  // Size 1 the other way: a node leaves instead (−k on its diagonal).
  active = f.factor_active;
  touch(active, 5, 6, 0);
  CHECK(f.error(active) < 1e-10);
  CHECK(f.update.rank() == 1);

  // Many: a peel front moves by 10 nodes (10 leave), and 12 others land.
  active = f.factor_active;
  touch(active, 10, 20, 0);
  touch(active, 40, 52, 1);
  CHECK(f.error(active) < 1e-10);
  CHECK(f.update.rank() == 22);

  // Back to the refactorisation's set: no correction left.
  active = f.factor_active;
  CHECK(f.error(active) < 1e-10);
  CHECK(f.update.rank() == 0);
  CHECK(f.update.changed());
}

TEST_CASE("past its capacity the correction declines until the next refactorisation") {
  Fixture f(8);
  std::vector<char> active = f.factor_active;
  touch(active, 30, 38, 1);  // 8 differ: the capacity
  CHECK(f.error(active) < 1e-10);
  touch(active, 38, 39, 1);  // 9 differ: too many
  CHECK_FALSE(f.update.update(active, f.factor));
  // Even a set within capacity is refused until refactored(): the state is spent.
  active = f.factor_active;
  CHECK_FALSE(f.update.update(active, f.factor));
  f.update.refactored(kSpring, f.factor_active);
  CHECK(f.update.update(active, f.factor));
  CHECK(f.update.rank() == 0);

  // The kept columns count against the capacity too: 8 dofs that came and
  // went leave no room for a ninth.
  active = f.factor_active;
  touch(active, 30, 38, 1);
  CHECK(f.error(active) < 1e-10);
  active = f.factor_active;
  touch(active, 60, 61, 1);
  CHECK_FALSE(f.update.update(active, f.factor));
}

TEST_CASE("with capacity 0 only the refactorisation's own set is accepted") {
  Fixture f(0);
  std::vector<char> active = f.factor_active;
  CHECK(f.error(active) < 1e-10);
  touch(active, 30, 31, 1);
  CHECK_FALSE(f.update.update(active, f.factor));
}

TEST_CASE("a plate peeled off the table: the same equilibria with the correction as without, in fewer factorisations") {
  auto config = [](int rank) {
    BodyConfig c = simtest::peeling_sheet();
    c.solver.tolerance = 1e-9;
    c.solver.contact_rank = rank;
    return c;
  };
  ElasticBody corrected(config(64)), plain(config(0));
  REQUIRE(corrected.solve().converged);
  REQUIRE(plain.solve().converged);
  const long f0c = corrected.solver().factorizations_total(), f0p = plain.solver().factorizations_total();
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  double worst = 0.0;
  for (int k = 1; k <= 80; ++k) {  // up 20 mm and sideways 8 mm in 0.25 / 0.1 mm steps
    T.translation() = Eigen::Vector3d(0.0001 * k, 0.0, 0.00025 * k);
    corrected.set_grasp_motion(0, T);
    plain.set_grasp_motion(0, T);
    REQUIRE(corrected.solve().converged);
    REQUIRE(plain.solve().converged);
    worst = std::max(worst, (corrected.positions() - plain.positions()).cwiseAbs().maxCoeff());
  }
  const long fc = corrected.solver().factorizations_total() - f0c, fp = plain.solver().factorizations_total() - f0p;
  MESSAGE("largest difference of a node position " << worst << " m; factorisations " << fc << " corrected, " << fp
                                                   << " without");
  CHECK(worst < 1e-8);  // the solves' own tolerance (1e-9 · h of displacement) is far below
  CHECK(fc < fp);
}

// The frictionless table contact (sim/contact.hpp) inside the quasi-static
// solve: a plate resting on the table under gravity, held at one edge, stays
// on the plane (no node below it beyond the penalty's sinking), the table's
// reaction and the gripper's force balance the weight, and lifting the held
// edge peels the plate off over the length the linear theory of a heavy
// strip predicts.
#include "sim/body.hpp"

#include <doctest/doctest.h>

#include <cmath>

using namespace softservo::sim;

namespace {

constexpr double kLength = 0.12, kWidth = 0.06, kThick = 0.003, kTable = 0.20;

BodyConfig plate(double E = 2e5) {
  BodyConfig c;
  c.origin = {0.40, -kWidth / 2, kTable};
  c.size = {kLength, kWidth, kThick};
  c.cells = {16, 2, 1};
  c.element = ElementType::Tet10;
  c.young_modulus = E;
  c.poisson_ratio = 0.3;
  c.density = 1100;  // a silicone sheet
  c.clamped.reset();
  c.grasps = {Face::XMinus};
  c.grasp_depth = 0.0;
  c.markers.clear();
  c.table.enabled = true;
  c.table.height = kTable;
  c.solver.tolerance = 1e-9;
  return c;
}

double weight(const BodyConfig& c) { return c.density * c.size.prod() * 9.81; }

// The gripper lifts the held edge straight up by dz (held level).
SolveStats lift(ElasticBody& body, double dz) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation().z() = dz;
  body.set_grasp_motion(0, T);
  return body.solve();
}

// How far from the held edge the bottom centre line first touches the table.
double detached_length(const ElasticBody& body) {
  const auto& mesh = body.mesh();
  const double tol = 1e-6;
  double first = kLength;
  for (int n = 0; n < body.node_count(); ++n) {
    const Eigen::Vector3d& X = mesh.rest()[n];
    if (std::abs(X.z() - kTable) > 1e-9 || std::abs(X.y()) > 1e-9) continue;  // bottom centre line
    if (body.position(n).z() < kTable + tol) first = std::min(first, X.x() - mesh.origin().x());
  }
  return first;
}

}  // namespace

TEST_CASE("a plate resting on the table under gravity: on the plane, the reaction balances the weight") {
  const BodyConfig c = plate();
  ElasticBody body(c);
  const SolveStats st = body.solve();
  REQUIRE(st.converged);
  const TableContact& table = *body.table();
  // The penalty lets a node sink by f/k: far below a micrometre here.
  CHECK(table.max_penetration(body.positions()) < 1e-6);
  // The plate lies flat: its top face stays within 1 % of the thickness of
  // where it was at rest.
  double lowest_top = 1e9, highest_top = -1e9;
  for (int n = 0; n < body.node_count(); ++n)
    if (body.mesh().rest()[n].z() > kTable + kThick - 1e-9) {
      lowest_top = std::min(lowest_top, body.position(n).z());
      highest_top = std::max(highest_top, body.position(n).z());
    }
  CHECK(lowest_top > kTable + 0.99 * kThick);
  CHECK(highest_top < kTable + 1.01 * kThick);
  // Vertical balance: table + gripper carry the weight (the gripper its
  // edge's share only).
  const double W = weight(c), R = table.reaction(body.positions()), G = -body.grasp_force(0).z();
  CHECK(R + G == doctest::Approx(W).epsilon(1e-6));
  CHECK(R > 0.9 * W);
  // Frictionless: the table pushes along z only, so nothing holds the plate
  // sideways but the gripper, which feels no horizontal force.
  CHECK(std::abs(body.grasp_force(0).x()) < 1e-6 * W);
}

TEST_CASE("lifting the held edge peels the plate off over the heavy strip's detached length") {
  const BodyConfig c = plate();
  ElasticBody body(c);
  REQUIRE(body.solve().converged);
  const int touching = body.table()->contact_count(body.positions());
  // A small lift (5 mm, linear theory): the strip leaves the table at ℓ
  // with zero slope and moment, and is held level at the gripper, so
  // q ℓ⁴ / (72 D) = δ, D = E t³ / (12 (1 − ν²)) per width (plane strain
  // across the 20:1 wide strip), q = ρ g t.
  const double delta = 0.005;
  REQUIRE(lift(body, delta).converged);
  const double D = c.young_modulus * std::pow(kThick, 3) / (12 * (1 - c.poisson_ratio * c.poisson_ratio));
  const double q = c.density * 9.81 * kThick;
  const double ell = std::pow(72 * D * delta / q, 0.25);
  const double measured = detached_length(body);
  MESSAGE("detached length " << 1e3 * measured << " mm, theory " << 1e3 * ell << " mm");
  // The detachment is found on the nodes (3.75 mm apart) of the centre line.
  CHECK(measured == doctest::Approx(ell).epsilon(0.15));
  const int touching_lifted = body.table()->contact_count(body.positions());
  CHECK(touching_lifted < touching);
  CHECK(body.table()->max_penetration(body.positions()) < 1e-6);
  // Lifting further peels more of it off; the far end stays down.
  REQUIRE(lift(body, 0.03).converged);
  CHECK(detached_length(body) > measured);
  CHECK(body.table()->contact_count(body.positions()) < touching_lifted);
  CHECK(body.table()->contact_count(body.positions()) > 0);
  // The gripper now carries the lifted part's weight.
  const double W = weight(c), R = body.table()->reaction(body.positions()), G = -body.grasp_force(0).z();
  CHECK(R + G == doctest::Approx(W).epsilon(1e-6));
  CHECK(G > 0.2 * W);
}

TEST_CASE("the lifted length depends on the material: four times stiffer peels off √2 times longer") {
  // ℓ ∝ (E/ρ)^¼ (the heavy strip): a stiffness change changes the shape, not
  // only the forces, because gravity and the table load the plate.
  ElasticBody soft(plate(2e5)), stiff(plate(8e5));
  REQUIRE(soft.solve().converged);
  REQUIRE(stiff.solve().converged);
  REQUIRE(lift(soft, 0.005).converged);
  REQUIRE(lift(stiff, 0.005).converged);
  const double ratio = detached_length(stiff) / detached_length(soft);
  MESSAGE("detached length ratio 4E : E = " << ratio);
  CHECK(ratio == doctest::Approx(std::sqrt(2.0)).epsilon(0.15));
}

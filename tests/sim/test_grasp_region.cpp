// Grasp regions (sim/grasp_region.hpp): faces and edges by name, the nodes
// an edge selects, and a thin sheet held at a corner.
#include "sim/body.hpp"
#include "sim_test_util.hpp"

#include <doctest/doctest.h>

#include <set>
#include <stdexcept>

using namespace softservo::sim;

TEST_CASE("grasp region names: 6 faces and 12 edges, each parsed back to itself") {
  const auto& names = grasp_region_names();
  CHECK(names.size() == 18);
  CHECK(std::set<std::string>(names.begin(), names.end()).size() == 18);
  for (const auto& n : names) CHECK(grasp_region_name(parse_grasp_region(n)) == n);
  CHECK(parse_grasp_region("x+y-").is_edge());
  CHECK(!parse_grasp_region("z+").is_edge());
  // Not an edge: the same axis twice, the wrong order, anything else.
  for (const char* bad : {"x-x+", "y+x-", "x", "x-y", "w+", "x-y+z-", ""})
    CHECK_THROWS_AS(parse_grasp_region(bad), std::invalid_argument);
  CHECK_THROWS_AS(GraspRegion(Face::YMinus, Face::YPlus), std::invalid_argument);
  // Either order of the two faces is the same edge.
  CHECK(grasp_region_name(GraspRegion(Face::ZPlus, Face::XMinus)) == "x-z+");
  CHECK(parse_grasp_region("x-y+").jaw_axis() == 2);
  CHECK(parse_grasp_region("x-").jaw_axis() == 2);
  CHECK(parse_grasp_region("z-").jaw_axis() == 1);
  CHECK(parse_grasp_region("x+y-").outward().isApprox(Eigen::Vector3d(1, -1, 0).normalized()));
}

TEST_CASE("an edge selects the nodes within the depth of both faces") {
  const BlockMesh mesh(Eigen::Vector3d::Zero(), {0.1, 0.06, 0.03}, {4, 3, 2});
  const double depth = 0.026;  // one cell along x (0.025), one along y (0.02) plus a bit
  const auto corner = select_region(mesh, parse_grasp_region("x-y+"), depth);
  const auto xs = mesh.select(Face::XMinus, depth), ys = mesh.select(Face::YPlus, depth);
  REQUIRE(!corner.empty());
  for (int n : corner) {
    CHECK(mesh.rest()[n].x() <= depth + 1e-12);
    CHECK(mesh.rest()[n].y() >= 0.06 - depth - 1e-12);
  }
  // 2 columns in x × 2 in y × 3 layers in z.
  CHECK(corner.size() == 12);
  CHECK(corner.size() < xs.size());
  CHECK(corner.size() < ys.size());
}

TEST_CASE(
    "a sheet on the table held at one corner: lifting the corner peels a corner off, the opposite one stays down") {
  BodyConfig c = simtest::peeling_sheet();  // the same sheet on the table, wider, coarser, held at a corner
  c.origin = {0.40, -0.04, 0.20};
  c.size = {0.12, 0.08, 0.003};
  c.cells = {6, 4, 1};
  c.grasps = {parse_grasp_region("x-y-")};
  c.grasp_depth = 0.01;
  ElasticBody body(c);
  REQUIRE(body.solve().converged);
  const int touching = body.table()->contact_count(body.positions());
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation().z() = 0.03;
  body.set_grasp_motion(0, T);
  REQUIRE(body.solve().converged);
  CHECK(body.table()->contact_count(body.positions()) < touching);
  // The held corner's neighbour along x rises more than the far corner,
  // which stays on the table.
  const auto& mesh = body.mesh();
  const int near = mesh.node(2, 0, 0), far = mesh.node(6, 4, 0);
  CHECK(body.position(near).z() > 0.20 + 0.005);
  CHECK(body.position(far).z() < 0.20 + 1e-4);
  CHECK(body.table()->max_penetration(body.positions()) < 1e-6);
}

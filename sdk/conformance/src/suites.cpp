// The suite of each kind: the checks its components get after the shared
// ones, and the shapes (m, n) they are tried at. One overload per row of
// softservo/kinds.hpp, found by the row: a kind without a suite here does
// not compile.
#include "kit.hpp"

namespace softservo::conformance::detail {

namespace {

struct Suite {
  std::vector<Check> checks;
  std::vector<Shape> shapes;
};

// m = 0 and no points: the shape of a kind that needs neither.
const std::vector<Shape> kNoShape{{0, 0}};
// Estimators and control laws: a few task dimensions, the common one first.
const std::vector<Shape> kTaskDims{{3, 0}, {2, 0}, {1, 0}, {4, 0}, {6, 0}};

// A world is exercised through the sim components that share it.
Suite suite(KindTag<World>) { return {{}, kNoShape}; }
Suite suite(KindTag<Camera>) { return {camera_checks(), kNoShape}; }
Suite suite(KindTag<Tracker>) { return {tracker_checks(), kNoShape}; }
Suite suite(KindTag<Feature>) {
  // Every small n, then the sizes of outlines: a Fourier descriptor of K
  // harmonics needs 2K + 1 points at least.
  std::vector<Shape> points;
  for (int n = 1; n <= 8; ++n) points.push_back({0, n});
  for (int n : {13, 16, 32, 64}) points.push_back({0, n});
  return {feature_checks(), points};
}
// Estimators and control laws: the square checks at the shape found, then
// the same at m > n (kit.hpp's tall_shapes()).
std::vector<Check> joined(std::vector<Check> a, const std::vector<Check>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}
Suite suite(KindTag<Estimator>) { return {joined(estimator_checks(), estimator_tall_checks()), kTaskDims}; }
Suite suite(KindTag<Controller>) { return {joined(controller_checks(), controller_tall_checks()), kTaskDims}; }
Suite suite(KindTag<Robot>) { return {joined(robot_checks(), robot_peer_checks()), kNoShape}; }
Suite suite(KindTag<Observer>) { return {observer_checks(), {{2, 0}, {1, 0}, {3, 0}}}; }

Suite suite_of(Kind kind) {
  if (!find_kind(kind)) return {{}, kNoShape};
  return visit_kind(kind, [](auto tag) { return suite(tag); });
}

}  // namespace

std::vector<Check> kind_checks(Kind kind) { return suite_of(kind).checks; }
std::vector<Shape> shapes_to_try(Kind kind) { return suite_of(kind).shapes; }

}  // namespace softservo::conformance::detail

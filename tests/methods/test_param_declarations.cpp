// Every component of the methods declares its parameters fully: a doc
// string, a default that passes its own check, bounds on every number
// (inspect prints them, conformance checks them), a set on every text, and
// constructs from its defaults alone when it has no required parameter.
#include "controllers/hirai_wada_controller.hpp"
#include "controllers/ibvs_controller.hpp"
#include "controllers/passivity_controllers.hpp"
#include "estimators/broyden_estimator.hpp"
#include "estimators/ensemble_estimator.hpp"
#include "estimators/fixed_estimator.hpp"
#include "estimators/least_squares_estimator.hpp"
#include "estimators/rls_estimator.hpp"
#include "estimators/sliding_window_estimator.hpp"
#include "features/angle_feature.hpp"
#include "features/curvature_feature.hpp"
#include "features/distance_feature.hpp"
#include "features/point_feature.hpp"
#include "method_context.hpp"

#include <doctest/doctest.h>

using namespace softservo;
using softservo::testing::method_context;

namespace {

struct Declared {
  const char* name;
  std::vector<ParamSpec> specs;
};

std::vector<Declared> all_components() {
  return {
      {"point", features::PointFeature::params()},
      {"distance", features::DistanceFeature::params()},
      {"angle", features::AngleFeature::params()},
      {"curvature", features::CurvatureFeature::params()},
      {"broyden", estimators::BroydenEstimator::params()},
      {"rls", estimators::RlsEstimator::params()},
      {"sliding_window", estimators::SlidingWindowEstimator::params()},
      {"ensemble", estimators::EnsembleEstimator::params()},
      {"fixed", estimators::FixedEstimator::params()},
      {"least_squares", estimators::LeastSquaresEstimator::params()},
      {"passivity", controllers::PassivityController::params()},
      {"robust_passivity", controllers::RobustPassivityController::params()},
      {"ibvs", controllers::IbvsController::params()},
      {"hirai_wada", controllers::HiraiWadaController::params()},
  };
}

const ParamSpec* find(const std::vector<ParamSpec>& specs, const std::string& name) {
  for (const auto& s : specs)
    if (s.name() == name) return &s;
  return nullptr;
}

}  // namespace

TEST_CASE("every parameter has a doc, a valid default, and bounds or a set") {
  for (const auto& c : all_components()) {
    for (const auto& s : c.specs) {
      CAPTURE(c.name);
      CAPTURE(s.name());
      CHECK(s.doc().size() > 20);
      if (s.default_value()) CHECK(s.check(*s.default_value()) == "");
      if (s.type() == ParamType::String && s.presence() == ParamSpec::Presence::Defaulted) CHECK(!s.allowed().empty());
      const bool numeric = s.type() == ParamType::Double || s.type() == ParamType::Int ||
                           s.type() == ParamType::Doubles || s.type() == ParamType::Ints;
      // numbers whose every value is meaningful are the exceptions: vectors in pixels
      // (bias, reference), v_slow (signed), and inline b̂ / Â matrices
      const bool unbounded_ok =
          s.name() == "bias" || s.name() == "reference" || s.name() == "v_slow" || s.name() == "parameters";
      if (numeric && !unbounded_ok) CHECK(s.has_bounds());
    }
  }
}

TEST_CASE("the contract names and defaults of docs/architecture.md §4") {
  const auto broyden = estimators::BroydenEstimator::params();
  REQUIRE(find(broyden, "gain"));
  CHECK(std::get<double>(*find(broyden, "gain")->default_value()) == 0.01);
  CHECK(find(broyden, "gain")->describe_range() == "(0.0, 1.0]");
  const auto rp = controllers::RobustPassivityController::params();
  for (const char* key : {"damping", "iss_gain", "slope", "limit", "max_velocity", "max_condition"})
    CHECK_MESSAGE(find(rp, key), key);
  CHECK(std::get<Doubles>(*find(rp, "damping")->default_value()) == Doubles{5.0});
  CHECK(find(rp, "damping")->scalar_ok());
  CHECK(std::get<double>(*find(rp, "iss_gain")->default_value()) == 0.01);
  CHECK(std::get<double>(*find(rp, "slope")->default_value()) == 3.0);
  CHECK(std::get<Doubles>(*find(rp, "limit")->default_value()) == Doubles{20.0});
  CHECK(find(rp, "limit")->scalar_ok());
}

TEST_CASE("components without required parameters construct from their defaults") {
  CHECK_NOTHROW(features::PointFeature(method_context(features::PointFeature::params(), {}, 2, 1)));
  CHECK_NOTHROW(features::DistanceFeature(method_context(features::DistanceFeature::params(), {}, 1, 2)));
  CHECK_NOTHROW(features::AngleFeature(method_context(features::AngleFeature::params(), {}, 1, 2)));
  CHECK_NOTHROW(features::CurvatureFeature(method_context(features::CurvatureFeature::params(), {}, 1, 3)));
  for (int m : {1, 2, 3, 4, 6}) {
    CAPTURE(m);
    CHECK_NOTHROW(estimators::BroydenEstimator(method_context(estimators::BroydenEstimator::params(), {}, m)));
    CHECK_NOTHROW(estimators::RlsEstimator(method_context(estimators::RlsEstimator::params(), {}, m)));
    CHECK_NOTHROW(
        estimators::SlidingWindowEstimator(method_context(estimators::SlidingWindowEstimator::params(), {}, m)));
    CHECK_NOTHROW(estimators::EnsembleEstimator(method_context(estimators::EnsembleEstimator::params(), {}, m)));
    CHECK_NOTHROW(controllers::PassivityController(method_context(controllers::PassivityController::params(), {}, m)));
    CHECK_NOTHROW(controllers::RobustPassivityController(
        method_context(controllers::RobustPassivityController::params(), {}, m)));
    CHECK_NOTHROW(controllers::IbvsController(method_context(controllers::IbvsController::params(), {}, m)));
  }
  CHECK_NOTHROW(controllers::HiraiWadaController(method_context(controllers::HiraiWadaController::params(), {}, 2)));
}

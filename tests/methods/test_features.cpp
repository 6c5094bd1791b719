// Features against hand-computed values, their analytic ∂η/∂s against central
// finite differences, and degenerate inputs flagged with finite output.
#include "features/angle_feature.hpp"
#include "features/curvature_feature.hpp"
#include "features/distance_feature.hpp"
#include "features/point_feature.hpp"
#include "method_context.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <memory>
#include <random>

using namespace softservo;
using namespace softservo::features;
using softservo::testing::method_context;

namespace {

struct Eval {
  FeatureStatus status;
  Vector eta;
  Matrix jac;
};

Eval eval(const Feature& f, const Vector& s) {
  Eval e{FeatureStatus::Ok, Vector::Constant(f.dimension(), 123.0), Matrix::Constant(f.dimension(), s.size(), 123.0)};
  e.status = f.eval(s, e.eta, e.jac);
  return e;
}

// max relative error of the analytic Jacobian against central differences
double fd_relative_error(const Feature& f, const Vector& s, double h = 1e-3) {
  const Eval at = eval(f, s);
  Matrix fd(f.dimension(), s.size());
  for (int k = 0; k < s.size(); ++k) {
    Vector sp = s, sm = s;
    sp(k) += h;
    sm(k) -= h;
    fd.col(k) = (eval(f, sp).eta - eval(f, sm).eta) / (2 * h);
  }
  return (fd - at.jac).norm() / at.jac.norm();
}

Vector random_points(std::mt19937_64& rng, int n) {
  std::uniform_real_distribution<double> px(0.0, 640.0);
  Vector s(2 * n);
  for (int k = 0; k < 2 * n; ++k) s(k) = px(rng);
  return s;
}

// eqs. (26)–(27) literally: circumcentre, then chord over diameter
double paper_curvature(const Vector& s) {
  const double u1 = s(0), v1 = s(1), u2 = s(2), v2 = s(3), u3 = s(4), v3 = s(5);
  const double vs = u1 * (v2 - v3) + u2 * (v3 - v1) + u3 * (v1 - v2);
  const double n1 = u1 * u1 + v1 * v1, n2 = u2 * u2 + v2 * v2, n3 = u3 * u3 + v3 * v3;
  const double ou = ((v2 - v3) * n1 + (v3 - v1) * n2 + (v1 - v2) * n3) / (2 * vs);
  const double ov = ((u3 - u2) * n1 + (u1 - u3) * n2 + (u2 - u1) * n3) / (2 * vs);
  return 0.5 * std::hypot(u1 - u3, v1 - v3) / std::hypot(u2 - ou, v2 - ov);
}

bool all_finite(const Eval& e) { return e.eta.allFinite() && e.jac.allFinite(); }

const Vector nan_points(int n) { return Vector::Constant(2 * n, std::nan("")); }

Vector pts(std::initializer_list<double> v) {
  Vector s(static_cast<Eigen::Index>(v.size()));
  int k = 0;
  for (double x : v) s(k++) = x;
  return s;
}

}  // namespace

TEST_CASE("point: eq. 21 is the pixel coordinates, Jacobian identity") {
  PointFeature f(method_context(PointFeature::params(), {}, 2, 1));
  const Eval e = eval(f, pts({3.5, 4.25}));
  CHECK(e.status == FeatureStatus::Ok);
  CHECK(e.eta(0) == 3.5);
  CHECK(e.eta(1) == 4.25);
  CHECK(e.jac.isApprox(Matrix::Identity(2, 2)));
  CHECK(eval(f, nan_points(1)).status == FeatureStatus::Degenerate);
  CHECK(all_finite(eval(f, nan_points(1))));
  CHECK_THROWS_AS(PointFeature(method_context(PointFeature::params(), {}, 2, 2)), ConfigError);
}

TEST_CASE("distance: midpoint, centroid and norm-to-bias (eq. 22) by hand") {
  const auto specs = DistanceFeature::params();
  DistanceFeature mid_u(method_context(specs, {}, 1, 2));
  DistanceFeature mid_v(method_context(specs, {{"axis", std::string("v")}}, 1, 2));
  DistanceFeature mid_both(method_context(specs, {{"axis", std::string("both")}}, 2, 2));
  const Vector s = pts({100, 50, 200, 80});
  CHECK(eval(mid_u, s).eta(0) == doctest::Approx(150.0));  // ρ1 = ½(μ1 + μ2)
  CHECK(eval(mid_v, s).eta(0) == doctest::Approx(65.0));
  CHECK(mid_both.dimension() == 2);
  CHECK(eval(mid_both, s).eta(1) == doctest::Approx(65.0));

  DistanceFeature norm1(method_context(specs, {{"mode", std::string("norm")}}, 1, 1));
  CHECK(eval(norm1, pts({3, 4})).eta(0) == doctest::Approx(5.0));  // ρ2 = ‖s3 − e‖
  DistanceFeature norm_biased(method_context(specs, {{"mode", std::string("norm")}, {"bias", Doubles{10, 10}}}, 1, 2));
  CHECK(eval(norm_biased, s).eta(0) == doctest::Approx(std::hypot(140.0, 55.0)));

  SUBCASE("norm at the bias is flagged, finite") {
    const Eval e = eval(norm1, pts({0, 0}));
    CHECK(e.status == FeatureStatus::Degenerate);
    CHECK(all_finite(e));
    CHECK(e.eta(0) == 0.0);
  }
  SUBCASE("non-finite input is flagged, finite") {
    CHECK(eval(mid_u, nan_points(2)).status == FeatureStatus::Degenerate);
    CHECK(all_finite(eval(norm_biased, nan_points(2))));
  }
}

TEST_CASE("angle: eq. 24 and the signed atan2 variant by hand") {
  const auto specs = AngleFeature::params();
  AngleFeature acos_f(method_context(specs, {}, 1, 2));
  AngleFeature atan_f(method_context(specs, {{"variant", std::string("atan2")}}, 1, 2));
  // l = (s1 − s2)/‖·‖
  CHECK(eval(acos_f, pts({10, 10, 0, 0})).eta(0) == doctest::Approx(M_PI / 4));
  CHECK(eval(acos_f, pts({10, -10, 0, 0})).eta(0) == doctest::Approx(M_PI / 4));
  CHECK(eval(atan_f, pts({10, 10, 0, 0})).eta(0) == doctest::Approx(M_PI / 4));
  CHECK(eval(atan_f, pts({10, -10, 0, 0})).eta(0) == doctest::Approx(-M_PI / 4));
  CHECK(eval(acos_f, pts({0, 0, 10, 0})).eta(0) == doctest::Approx(M_PI));
  AngleFeature vertical(method_context(specs, {{"reference", Doubles{0, 2}}}, 1, 2));
  CHECK(eval(vertical, pts({5, 0, 0, 0})).eta(0) == doctest::Approx(M_PI / 2));

  SUBCASE("arccos value keeps precision near 0 where acos would not") {
    const double tiny = 1e-7;  // acos(cos(1e-7)) loses half the digits
    CHECK(eval(acos_f, pts({1, std::tan(tiny), 0, 0})).eta(0) == doctest::Approx(tiny).epsilon(1e-9));
  }
  SUBCASE("coincident points are flagged, finite") {
    const Eval e = eval(atan_f, pts({5, 5, 5, 5}));
    CHECK(e.status == FeatureStatus::Degenerate);
    CHECK(all_finite(e));
  }
  SUBCASE("arccos exactly on its kink is flagged, finite") {
    const Eval e = eval(acos_f, pts({10, 0, 0, 0}));
    CHECK(e.status == FeatureStatus::Degenerate);
    CHECK(e.eta(0) == 0.0);
    CHECK(all_finite(e));
    CHECK(eval(atan_f, pts({10, 0, 0, 0})).status == FeatureStatus::Ok);  // smooth there
  }
  CHECK_THROWS_AS(AngleFeature(method_context(specs, {}, 1, 3)), ConfigError);
  CHECK_THROWS_AS(AngleFeature(method_context(specs, {{"reference", Doubles{0, 0}}}, 1, 2)), ConfigError);
}

TEST_CASE("curvature: eqs. 26-27 by hand and against the literal circumcentre formula") {
  const auto specs = CurvatureFeature::params();
  CurvatureFeature f(method_context(specs, {}, 1, 3));
  CurvatureFeature signed_f(method_context(specs, {{"signed", true}}, 1, 3));
  // s1 s3 a diameter (right angle at s2): ξ = 1, the paper's "circle"
  CHECK(eval(f, pts({0, 0, 50, 50, 100, 0})).eta(0) == doctest::Approx(1.0));
  // ς = −1000, ‖s1 − s2‖ = ‖s2 − s3‖ = √2600
  CHECK(eval(f, pts({0, 0, 50, 10, 100, 0})).eta(0) == doctest::Approx(1000.0 / 2600.0));
  CHECK(eval(signed_f, pts({0, 0, 50, 10, 100, 0})).eta(0) == doctest::Approx(-1000.0 / 2600.0));
  CHECK(eval(signed_f, pts({0, 0, 50, -10, 100, 0})).eta(0) == doctest::Approx(1000.0 / 2600.0));

  std::mt19937_64 rng(7);
  for (int trial = 0; trial < 50; ++trial) {
    const Vector s = random_points(rng, 3);
    const double expected = paper_curvature(s);
    if (expected < 1e-3) continue;
    CHECK(eval(f, s).eta(0) == doctest::Approx(expected).epsilon(1e-9));
  }

  SUBCASE("collinear points: ξ = 0, flagged, no division by zero") {
    for (const Vector& s : {pts({0, 0, 1, 1, 2, 2}), pts({0, 0, 1e6, 1, 2e6, 2}), pts({0, 0, 3, 0, 1, 0})}) {
      const Eval e = eval(f, s);
      CHECK(e.status == FeatureStatus::Degenerate);
      CHECK(e.eta(0) == 0.0);
      CHECK(all_finite(e));
    }
  }
  SUBCASE("coincident points are flagged, finite") {
    const Eval e = eval(f, pts({4, 4, 4, 4, 9, 1}));
    CHECK(e.status == FeatureStatus::Degenerate);
    CHECK(all_finite(e));
    CHECK(all_finite(eval(f, nan_points(3))));
  }
  CHECK_THROWS_AS(CurvatureFeature(method_context(specs, {}, 1, 2)), ConfigError);
}

TEST_CASE("every feature's analytic Jacobian matches central differences (rel. err < 1e-6)") {
  std::mt19937_64 rng(42);
  std::vector<std::pair<std::unique_ptr<Feature>, int>> features;  // feature, points
  features.emplace_back(std::make_unique<PointFeature>(method_context(PointFeature::params(), {}, 2, 1)), 1);
  for (int n : {1, 2, 5}) {
    const auto specs = DistanceFeature::params();
    features.emplace_back(
        std::make_unique<DistanceFeature>(method_context(specs, {{"axis", std::string("both")}}, 2, n)), n);
    features.emplace_back(std::make_unique<DistanceFeature>(method_context(specs, {{"axis", std::string("v")}}, 1, n)),
                          n);
    features.emplace_back(std::make_unique<DistanceFeature>(method_context(
                              specs, {{"mode", std::string("norm")}, {"bias", Doubles{320, 240}}}, 1, n)),
                          n);
  }
  for (const char* variant : {"arccos", "atan2"})
    features.emplace_back(
        std::make_unique<AngleFeature>(method_context(
            AngleFeature::params(), {{"variant", std::string(variant)}, {"reference", Doubles{0.6, -0.8}}}, 1, 2)),
        2);
  for (bool sgn : {false, true})
    features.emplace_back(
        std::make_unique<CurvatureFeature>(method_context(CurvatureFeature::params(), {{"signed", sgn}}, 1, 3)), 3);

  for (auto& [f, n] : features) {
    int checked = 0;
    for (int trial = 0; checked < 40 && trial < 400; ++trial) {
      const Vector s = random_points(rng, n);
      if (eval(*f, s).status != FeatureStatus::Ok) continue;
      // keep away from the kinks (arccos at 0/π, unsigned curvature at flat) where a
      // central difference straddles a non-differentiable point
      const Eval e = eval(*f, s);
      if (f->unit() == "rad" && (std::fabs(e.eta(0)) < 1e-2 || std::fabs(std::fabs(e.eta(0)) - M_PI) < 1e-2)) continue;
      if (f->unit().empty() && std::fabs(e.eta(0)) < 1e-2) continue;
      const double err = fd_relative_error(*f, s);
      CHECK(err < 1e-6);
      ++checked;
    }
    CHECK(checked == 40);
  }
}

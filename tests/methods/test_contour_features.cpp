// The contour features (fourier_contour, moments, centerline) against shapes
// whose answer is known in closed form, their analytic ∂η/∂s against central
// differences at several point counts N, harmonic counts K and degrees d,
// and degenerate outlines flagged with finite output.
#include "features/centerline_feature.hpp"
#include "features/fourier_contour_feature.hpp"
#include "features/moments_feature.hpp"
#include "method_context.hpp"

#include <softservo/error.hpp>

#include <doctest/doctest.h>

#include <cmath>
#include <complex>
#include <map>
#include <random>
#include <string>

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

// Worst relative row error of ∂η/∂s against central differences.
double fd_error(const Feature& f, const Vector& s, double h = 1e-4) {
  const Eval at = eval(f, s);
  double worst = 0.0;
  Matrix fd(f.dimension(), s.size());
  for (int k = 0; k < s.size(); ++k) {
    Vector sp = s, sm = s;
    sp(k) += h;
    sm(k) -= h;
    fd.col(k) = (eval(f, sp).eta - eval(f, sm).eta) / (2 * h);
  }
  for (int i = 0; i < fd.rows(); ++i) {
    const double scale = std::max({at.jac.row(i).cwiseAbs().maxCoeff(), fd.row(i).cwiseAbs().maxCoeff(), 1e-9});
    worst = std::max(worst, (at.jac.row(i) - fd.row(i)).cwiseAbs().maxCoeff() / scale);
  }
  return worst;
}

// N points of a closed curve, counter-clockwise on screen (v down), the
// polar radius r(φ) = R(1 + a cos 3φ + b sin 2φ) about (cu, cv), turned by
// `turn` and starting at polar angle `start`.
Vector star(int N, double R = 80, double a = 0.15, double b = 0.1, double start = 0.3, double cu = 320, double cv = 240,
            double turn = 0.0) {
  Vector s(2 * N);
  for (int j = 0; j < N; ++j) {
    const double phi = start + 2 * M_PI * j / N;
    const double r = R * (1 + a * std::cos(3 * phi) + b * std::sin(2 * phi));
    s(2 * j) = cu + r * std::cos(phi + turn);
    s(2 * j + 1) = cv - r * std::sin(phi + turn);  // v down: counter-clockwise on screen
  }
  return s;
}

// An ellipse with semi-axes (a, b), major axis at θ from +u towards +v.
Vector ellipse(int N, double a, double b, double theta, double cu = 300, double cv = 200, double start = 0.0) {
  Vector s(2 * N);
  for (int j = 0; j < N; ++j) {
    const double phi = start + 2 * M_PI * j / N;
    // counter-clockwise on screen: the parameter turns from +u towards −v
    const double x = a * std::cos(phi), y = -b * std::sin(phi);
    s(2 * j) = cu + x * std::cos(theta) - y * std::sin(theta);
    s(2 * j + 1) = cv + x * std::sin(theta) + y * std::cos(theta);
  }
  return s;
}

Vector jitter(Vector s, double size, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-size, size);
  for (int i = 0; i < s.size(); ++i) s(i) += u(rng);
  return s;
}

std::complex<double> harmonic(const Eval& e, int k, bool negative = true) {
  const int per = negative ? 4 : 2;
  const int row = per * (std::abs(k) - 1) + (k < 0 ? 2 : 0);
  return {e.eta(row), e.eta(row + 1)};
}

FourierContourFeature fourier(int N, int K, bool negative = true) {
  return FourierContourFeature(
      method_context(FourierContourFeature::params(), {{"harmonics", std::int64_t{K}}, {"negative", negative}}, 1, N));
}

}  // namespace

TEST_CASE("fourier_contour: a circle is c_1 = R e^{iα}, an ellipse c_±1 = (a ± b)/2, at any N") {
  for (int N : {7, 16, 33, 64}) {
    CAPTURE(N);
    const auto f = fourier(N, 3);
    REQUIRE(f.dimension() == 12);
    const Eval c = eval(f, star(N, 50, 0, 0, 0.4));
    CHECK(c.status == FeatureStatus::Ok);
    CHECK(std::abs(harmonic(c, 1) - std::polar(50.0, 0.4)) < 1e-9);
    for (int k : {-1, 2, -2, 3, -3}) CHECK(std::abs(harmonic(c, k)) < 1e-9);
    // An ellipse at angle θ on screen: z = u − iv turns it by −θ in the y-up plane.
    const Eval e = eval(f, ellipse(N, 60, 20, 0.0));
    CHECK(std::abs(harmonic(e, 1) - 40.0) < 1e-9);
    CHECK(std::abs(harmonic(e, -1) - 20.0) < 1e-9);
  }
}

TEST_CASE("fourier_contour: translation invariant, a shifted start turns c_k by e^{2πik/N}, size scales") {
  const int N = 32;
  const auto f = fourier(N, 4);
  const Vector s = star(N);
  const Eval a = eval(f, s);
  Vector moved = s;
  for (int j = 0; j < N; ++j) {
    moved(2 * j) += 17.25;
    moved(2 * j + 1) -= 9.5;
  }
  CHECK((eval(f, moved).eta - a.eta).cwiseAbs().maxCoeff() < 1e-10);
  Vector shifted(2 * N);  // the same outline, starting one point later
  for (int j = 0; j < N; ++j) shifted.segment<2>(2 * j) = s.segment<2>(2 * ((j + 1) % N));
  const Eval b = eval(f, shifted);
  for (int k : {1, -1, 2, -2, 3, -3, 4, -4})
    CHECK(std::abs(harmonic(b, k) - harmonic(a, k) * std::polar(1.0, 2 * M_PI * k / N)) < 1e-9);
  const Eval big = eval(f, star(N, 160));
  CHECK(std::abs(harmonic(big, 1) - 2.0 * harmonic(a, 1)) < 1e-9);
}

TEST_CASE("fourier_contour: ∂η/∂s against differences at N = 7..64, K = 1..16, both sides") {
  std::mt19937_64 rng(3);
  int checked = 0;
  for (int N : {7, 8, 13, 32, 64})
    for (int K : {1, 3, 8, 16})
      for (bool negative : {true, false}) {
        if (N < 2 * K + 1) continue;
        const auto f = fourier(N, K, negative);
        CHECK(f.dimension() == (negative ? 4 : 2) * K);
        const Vector s = jitter(star(N), 3.0, rng);
        CAPTURE(N);
        CAPTURE(K);
        CHECK(fd_error(f, s) < 1e-6);
        ++checked;
      }
  CHECK(checked == 26);
}

TEST_CASE("fourier_contour: too few points for K is a clear configuration error; collapsed outline flagged") {
  CHECK_THROWS_WITH_AS(fourier(6, 3), doctest::Contains("3 harmonics need at least 7 points"), ConfigError);
  const auto f = fourier(9, 2);
  Vector s = Vector::Constant(18, 100.0);
  const Eval e = eval(f, s);
  CHECK(e.status == FeatureStatus::Degenerate);
  CHECK(e.eta.allFinite());
  CHECK(e.jac.allFinite());
  Vector nan = Vector::Constant(18, std::nan(""));
  const Eval n = eval(f, nan);
  CHECK(n.status == FeatureStatus::Degenerate);
  CHECK((n.eta.allFinite() && n.jac.allFinite()));
}

namespace {

MomentsFeature moments(int N, std::map<std::string, Value> over = {}) {
  return MomentsFeature(method_context(MomentsFeature::params(), over, 1, N));
}

}  // namespace

TEST_CASE("moments: a rectangle's area, centroid and orientation by hand; clockwise is negative area") {
  // 40 × 10 px, centred at (100, 50), counter-clockwise on screen (v down):
  // right-bottom → right-top → left-top → left-bottom.
  Vector s(8);
  s << 120, 55, 120, 45, 80, 45, 80, 55;
  const auto f = moments(4);
  REQUIRE(f.dimension() == 4);
  const Eval e = eval(f, s);
  CHECK(e.status == FeatureStatus::Ok);
  CHECK(e.eta(0) == doctest::Approx(400.0));
  CHECK(e.eta(1) == doctest::Approx(100.0));
  CHECK(e.eta(2) == doctest::Approx(50.0));
  CHECK(std::abs(e.eta(3)) < 1e-12);  // long side along u
  Vector cw(8);
  for (int j = 0; j < 4; ++j) cw.segment<2>(2 * j) = s.segment<2>(2 * (3 - j));
  const Eval r = eval(f, cw);
  CHECK(r.eta(0) == doctest::Approx(-400.0));
  CHECK(r.eta(1) == doctest::Approx(100.0));
  CHECK(r.eta(2) == doctest::Approx(50.0));
}

TEST_CASE("moments: an ellipse's orientation at any angle, returned within ±90° of axis_deg") {
  for (int N : {16, 64, 200})
    for (double deg : {-80.0, -30.0, 0.0, 25.0, 60.0, 89.0}) {
      CAPTURE(N);
      CAPTURE(deg);
      const double th = deg * M_PI / 180;
      const Eval e = eval(moments(N), ellipse(N, 70, 25, th));
      CHECK(e.status == FeatureStatus::Ok);
      CHECK(e.eta(3) == doctest::Approx(th).epsilon(1e-9));
      // The polygon's area tends to πab; its centroid is the ellipse's centre.
      const double polygon = 0.5 * N * 70 * 25 * std::sin(2 * M_PI / N);
      CHECK(e.eta(0) == doctest::Approx(polygon));
      CHECK(e.eta(1) == doctest::Approx(300.0));
      CHECK(e.eta(2) == doctest::Approx(200.0));
    }
  // A vertical ellipse sits on the default wrap (θ = ±90°); with axis_deg = 90 it does not.
  const Eval v = eval(moments(32, {{"axis_deg", 90.0}}), ellipse(32, 70, 25, 95 * M_PI / 180));
  CHECK(v.eta(3) == doctest::Approx(95 * M_PI / 180));
  const Eval w = eval(moments(32, {{"axis_deg", 90.0}}), ellipse(32, 70, 25, 175 * M_PI / 180));
  CHECK(w.eta(3) == doctest::Approx(175 * M_PI / 180));
}

TEST_CASE("moments: ∂η/∂s against differences at N = 3..128, every component set, any orientation") {
  std::mt19937_64 rng(5);
  const std::vector<Strings> sets{
      {"area", "centroid", "orientation"}, {"area"}, {"centroid", "orientation"}, {"orientation"}};
  for (int N : {3, 4, 5, 9, 16, 50, 128})
    for (const auto& comp : sets)
      for (double turn : {0.0, 1.2, 2.9}) {
        CAPTURE(N);
        CAPTURE(turn);
        const auto f = moments(N, {{"components", comp}});
        Vector s = N == 3 ? Vector(star(3, 80, 0, 0, 0.2, 300, 200, turn))
                          : jitter(star(N, 80, 0.2, 0.15, 0.3, 300, 200, turn), 2.0, rng);
        if (N == 3) s(0) += 25;  // an irregular triangle (a regular one has no major axis)
        const Eval e = eval(f, s);
        REQUIRE(e.status == FeatureStatus::Ok);
        CHECK(fd_error(f, s) < 1e-6);
      }
}

TEST_CASE("moments: collinear and coincident points, regular polygons and circles are flagged, finite") {
  const auto f = moments(6);
  Vector line(12), same = Vector::Constant(12, 7.0);
  for (int j = 0; j < 6; ++j) line.segment<2>(2 * j) << 10.0 + 5 * j, 20.0 + 3 * j;
  for (const Vector& s : {line, same}) {
    const Eval e = eval(f, s);
    CHECK(e.status == FeatureStatus::Degenerate);
    CHECK((e.eta.allFinite() && e.jac.allFinite()));
  }
  const Eval circle = eval(moments(40), star(40, 50, 0, 0));
  CHECK(circle.status == FeatureStatus::Degenerate);
  CHECK(circle.eta(3) == 0.0);  // θ0
  CHECK(circle.eta(0) > 7000);  // area and centroid stay exact
  // Without orientation a circle is a fine outline.
  CHECK(eval(moments(40, {{"components", Strings{"area", "centroid"}}}), star(40, 50, 0, 0)).status ==
        FeatureStatus::Ok);
  CHECK_THROWS_WITH_AS(moments(5, {{"components", Strings{"area", "area"}}}), doctest::Contains("twice"), ConfigError);
}

namespace {

CenterlineFeature centerline(int N, int degree, const std::string& parameter = "index",
                             const std::string& ends = "free") {
  return CenterlineFeature(method_context(
      CenterlineFeature::params(), {{"degree", std::int64_t{degree}}, {"parameter", parameter}, {"ends", ends}}, 1, N));
}

// Points of a Bézier curve with control points P (rows) at parameters t.
Vector bezier(const Matrix& P, const std::vector<double>& t) {
  const int d = static_cast<int>(P.rows()) - 1;
  Vector s(2 * static_cast<int>(t.size()));
  for (std::size_t j = 0; j < t.size(); ++j) {
    Eigen::Vector2d p = Eigen::Vector2d::Zero();
    for (int m = 0; m <= d; ++m) {
      double binom = 1;
      for (int i = 0; i < m; ++i) binom = binom * (d - i) / (i + 1);
      p += binom * std::pow(t[j], m) * std::pow(1 - t[j], d - m) * P.row(m).transpose();
    }
    s.segment<2>(2 * static_cast<Eigen::Index>(j)) = p;
  }
  return s;
}

}  // namespace

TEST_CASE("centerline: a sampled Bézier curve gives back its control points, free or fixed ends") {
  Matrix P(4, 2);
  P << 100, 300, 180, 120, 330, 380, 420, 200;
  for (int N : {4, 7, 20, 64}) {
    std::vector<double> t;
    for (int j = 0; j < N; ++j) t.push_back(static_cast<double>(j) / (N - 1));
    const Vector s = bezier(P, t);
    for (const char* ends : {"free", "fixed"}) {
      CAPTURE(N);
      CAPTURE(ends);
      const auto f = centerline(N, 3, "index", ends);
      REQUIRE(f.dimension() == 8);
      const Eval e = eval(f, s);
      CHECK(e.status == FeatureStatus::Ok);
      for (int m = 0; m < 4; ++m) {
        CHECK(e.eta(2 * m) == doctest::Approx(P(m, 0)));
        CHECK(e.eta(2 * m + 1) == doctest::Approx(P(m, 1)));
      }
    }
  }
  // Unevenly spaced points on a straight line: with chord parameters the
  // cubic's control points are at thirds of the line, whatever the spacing.
  const std::vector<double> uneven{0.0, 0.05, 0.1, 0.3, 0.35, 0.7, 0.95, 1.0};
  Vector line(16);
  for (int j = 0; j < 8; ++j) line.segment<2>(2 * j) << 50 + 300 * uneven[j], 80 + 120 * uneven[j];
  const Eval c = eval(centerline(8, 3, "chord"), line);
  CHECK(c.status == FeatureStatus::Ok);
  for (int m = 0; m < 4; ++m) {
    CHECK(c.eta(2 * m) == doctest::Approx(50 + 100.0 * m));
    CHECK(c.eta(2 * m + 1) == doctest::Approx(80 + 40.0 * m));
  }
}

TEST_CASE("centerline: fixed ends pass through the first and last point") {
  std::mt19937_64 rng(9);
  Matrix P(3, 2);
  P << 0, 0, 100, 150, 200, 0;
  std::vector<double> t;
  for (int j = 0; j < 15; ++j) t.push_back(j / 14.0);
  const Vector s = jitter(bezier(P, t), 4.0, rng);
  for (const char* parameter : {"index", "chord"}) {
    const Eval e = eval(centerline(15, 3, parameter, "fixed"), s);
    CHECK(e.eta.head<2>() == s.head<2>());
    CHECK(e.eta.tail<2>() == s.tail<2>());
  }
}

TEST_CASE("centerline: ∂η/∂s against differences (1e-5) at N = 2..80, d = 1..7, both parameters and ends") {
  std::mt19937_64 rng(11);
  Matrix P(4, 2);
  P << 60, 300, 200, 100, 380, 420, 560, 220;
  int checked = 0;
  for (int N : {2, 3, 5, 8, 17, 40, 80})
    for (int d : {1, 2, 3, 5, 7}) {
      if (N < d + 1) continue;
      std::vector<double> t;
      for (int j = 0; j < N; ++j) t.push_back(std::pow(static_cast<double>(j) / (N - 1), 1.3));
      const Vector s = jitter(bezier(P, t), 1.0, rng);  // (points closer than 5 % of the spacing are flagged)
      for (const char* parameter : {"index", "chord"})
        for (const char* ends : {"free", "fixed"}) {
          CAPTURE(N);
          CAPTURE(d);
          CAPTURE(parameter);
          CAPTURE(ends);
          const auto f = centerline(N, d, parameter, ends);
          CHECK(f.dimension() == 2 * (d + 1));
          CHECK(eval(f, s).status == FeatureStatus::Ok);
          CHECK(fd_error(f, s) < 1e-5);
          ++checked;
        }
    }
  CHECK(checked == 104);
}

TEST_CASE(
    "centerline: coincident points flagged under chord, collapsed lines flagged, finite; too few points refused") {
  Vector s(12);
  s << 10, 10, 20, 15, 20, 15, 40, 30, 50, 32, 60, 40;  // points 1 and 2 coincide
  const Eval c = eval(centerline(6, 3, "chord"), s);
  CHECK(c.status == FeatureStatus::Degenerate);
  CHECK((c.eta.allFinite() && c.jac.allFinite()));
  CHECK(eval(centerline(6, 3, "index"), s).status == FeatureStatus::Ok);  // linear: nothing to flag
  const Eval z = eval(centerline(6, 3, "index"), Vector::Constant(12, 5.0));
  CHECK(z.status == FeatureStatus::Degenerate);
  CHECK((z.eta.allFinite() && z.jac.allFinite()));
  CHECK_THROWS_WITH_AS(centerline(3, 3), doctest::Contains("degree 3 needs at least 4 points"), ConfigError);
}

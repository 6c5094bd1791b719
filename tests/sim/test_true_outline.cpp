// The true outline (ElasticWorld::true_outline, sim/silhouette.hpp) and the
// `sim.outline` ground-truth tracker: the outline of a rigid block is the
// convex hull of its projected corners; of a deformed body, exactly the
// boundary of the pixels the renderer fills with it (rest, squeezed, bent,
// rolled up to 170°); `sim.outline` orders it as `contour` does
// (counter-clockwise, equal arc length, start nearest a marker; a beam's
// centre line end to end). Also: the plain backdrop renders the backdrop
// and the supports in one colour and leaves the default images alone.
#include "sim/outline_truth.hpp"
#include "sim_test_util.hpp"

#include <doctest/doctest.h>

#include <opencv2/imgproc.hpp>

#include <cmath>
#include <memory>

using namespace softservo::sim;
using softservo::outline::Point;
using softservo::outline::Points;

namespace {

WorldConfig plain_sponge(double roll_deg = 0.0, bool two_grasps = true) {
  WorldConfig w;
  w.body.markers.clear();
  if (two_grasps) {
    w.body.clamped.reset();
    w.body.grasps = {Face::XMinus, Face::XPlus};
  }
  w.camera.roll_deg = roll_deg;
  w.camera.intensity_noise = 0.0;
  w.render.backdrop = Backdrop::Plain;
  w.render.grippers = false;
  w.render.threads = 1;
  return w;
}

// A foam beam 300 × 30 × 30 mm, quadratic tetrahedra, clamped at x-, held
// at x+ (the configs/shape/beam_s_bend.toml body), seen from the side.
WorldConfig plain_beam() {
  WorldConfig w;
  auto& b = w.body;
  b.size = {0.30, 0.03, 0.03};
  b.origin = {0.30, -0.015, 0.20};
  b.cells = {10, 1, 1};
  b.element = ElementType::Tet10;
  b.clamped = Face::XMinus;
  b.grasps = {Face::XPlus};
  b.grasp_depth = 0.015;
  b.markers.clear();
  w.camera.position = {0.45, -0.55, 0.50};
  w.camera.look_at = {0.45, 0.0, 0.20};
  w.camera.intensity_noise = 0.0;
  w.render.backdrop = Backdrop::Plain;
  w.render.grippers = false;
  w.render.threads = 1;
  return w;
}

// Pixels the renderer filled with the body (plain backdrop at grey 25, no
// markers, no noise: the body is brighter than 60 everywhere) against pixel
// centres inside the true outline. Pixels within `band` px of the outline
// may go either way (a centre exactly on an edge; distortion's curves).
struct MaskAgreement {
  long body = 0, disagree = 0;
};

MaskAgreement compare(const cv::Mat& image, const Points& outline, double band) {
  std::vector<cv::Point2f> poly;
  for (const auto& p : outline) poly.emplace_back(static_cast<float>(p.x()), static_cast<float>(p.y()));
  MaskAgreement a;
  for (int r = 0; r < image.rows; ++r)
    for (int c = 0; c < image.cols; ++c) {
      const bool filled = image.at<std::uint8_t>(r, c) > 60;
      const double d = cv::pointPolygonTest(poly, cv::Point2f(static_cast<float>(c), static_cast<float>(r)), true);
      a.body += filled;
      if (std::abs(d) <= band) continue;
      if (filled != (d > 0)) ++a.disagree;
    }
  return a;
}

void deform(ElasticWorld& w, const Eigen::Vector3d& move, double turn_deg = 0.0) {
  for (int g = 0; g < w.body().grasp_count(); ++g) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    const Eigen::Vector3d c = w.body().grasp_center(g);
    T.translate((g == 0 ? 1.0 : -1.0) * move);
    T.translate(c);
    T.rotate(Eigen::AngleAxisd((g == 0 ? 1.0 : -1.0) * turn_deg * M_PI / 180, Eigen::Vector3d::UnitY()));
    T.translate(-c);
    w.body().set_grasp_motion(g, T);
  }
  REQUIRE(w.body().solve().converged);
}

}  // namespace

TEST_CASE("true outline of a rigid block: the convex hull of its projected corners, counter-clockwise") {
  for (double roll : {0.0, 30.0, 170.0}) {
    CAPTURE(roll);
    ElasticWorld w(plain_sponge(roll));
    Points outline;
    REQUIRE(w.true_outline(outline));
    CHECK(softservo::outline::screen_area(outline) > 0);
    Points corners;
    std::vector<cv::Point2f> corners_f;
    const auto& cfg = w.body().config();
    for (int k = 0; k < 8; ++k) {
      const Eigen::Vector3d X = cfg.origin + Eigen::Vector3d((k & 1) * cfg.size.x(), (k >> 1 & 1) * cfg.size.y(),
                                                             (k >> 2 & 1) * cfg.size.z());
      Eigen::Vector2d p;
      REQUIRE(w.camera().project(X, p));
      corners.push_back(p);
      corners_f.emplace_back(static_cast<float>(p.x()), static_cast<float>(p.y()));
    }
    std::vector<int> hull;  // which corners (the exact ones are compared)
    cv::convexHull(corners_f, hull);
    Points hull_pts;
    for (int h : hull) hull_pts.push_back(corners[static_cast<std::size_t>(h)]);
    CHECK(std::abs(softservo::outline::screen_area(outline)) ==
          doctest::Approx(std::abs(softservo::outline::screen_area(hull_pts))).epsilon(1e-9));
    softservo::outline::Polyline poly;
    poly.assign(outline, true);
    for (const auto& h : hull_pts) CHECK(poly.distance(h) < 1e-9);
  }
}

TEST_CASE("true outline: exactly the boundary of the body's pixels, at rest, squeezed, twisted and rolled") {
  struct Case {
    const char* what;
    double roll;
    Eigen::Vector3d move;
    double turn;
  };
  for (const Case& c : {Case{"rest", 0.0, Eigen::Vector3d::Zero(), 0.0},
                        Case{"squeezed 15 mm", 0.0, Eigen::Vector3d(0.0075, 0, 0), 0.0},
                        Case{"squeezed and lifted", 30.0, Eigen::Vector3d(0.008, 0, 0.01), 0.0},
                        Case{"ends turned 15°", 170.0, Eigen::Vector3d(0.004, 0, 0), 15.0}}) {
    CAPTURE(c.what);
    ElasticWorld w(plain_sponge(c.roll));
    w.start();
    deform(w, c.move, c.turn);
    cv::Mat image;
    w.render(image);
    Points outline;
    REQUIRE(w.true_outline(outline));
    const MaskAgreement a = compare(image, outline, 1e-3);
    CHECK(a.body > 10000);
    CHECK(a.disagree == 0);
  }
}

TEST_CASE("true outline of a bent beam (quadratic tetrahedra) and under lens distortion") {
  {
    ElasticWorld w(plain_beam());
    w.start();
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translate(Eigen::Vector3d(-0.02, 0, 0.05));
    w.body().set_grasp_motion(0, T);
    REQUIRE(w.body().solve().converged);
    cv::Mat image;
    w.render(image);
    Points outline;
    REQUIRE(w.true_outline(outline));
    const MaskAgreement a = compare(image, outline, 1e-3);
    CHECK(a.body > 5000);
    CHECK(a.disagree == 0);
  }
  {
    WorldConfig cfg = plain_sponge();
    cfg.camera.distortion = {-0.2, 0.05, 0.001, -0.001, 0.0};
    ElasticWorld w(cfg);
    w.start();
    deform(w, Eigen::Vector3d(0.006, 0, 0.004));
    cv::Mat image;
    w.render(image);
    Points outline;
    REQUIRE(w.true_outline(outline));
    // The image is remapped (bilinear) from the ideal one: within a pixel
    // of the outline a pixel may blend both sides.
    const MaskAgreement a = compare(image, outline, 1.0);
    CHECK(a.body > 10000);
    CHECK(a.disagree == 0);
  }
}

TEST_CASE("sim.outline: closed, counter-clockwise, equal arc length, starting nearest its marker") {
  WorldConfig cfg = plain_sponge();
  cfg.body.markers = {{Face::ZPlus, 0.97, 0.5}};  // near the x+ edge of the top face
  auto w = std::make_shared<ElasticWorld>(cfg);
  w->start();
  for (int N : {16, 64, 257}) {
    CAPTURE(N);
    SimOutline t(simtest::context(SimOutline::params(), {{"count", std::int64_t{N}}, {"start_marker", std::int64_t{0}}},
                                  w.get()));
    softservo::PointSet s;
    t.init(nullptr, {0.0, softservo::Vector()}, s);
    REQUIRE(s.size() == N);
    CHECK(s.all_valid());
    Points pts;
    for (int i = 0; i < N; ++i) pts.emplace_back(s.uv(2 * i), s.uv(2 * i + 1));
    CHECK(softservo::outline::screen_area(pts) > 0);
    Points outline;
    REQUIRE(w->true_outline(outline));
    softservo::outline::Polyline poly;
    poly.assign(outline, true);
    const double step = poly.length() / N;
    for (int i = 0; i < N; ++i) {
      CHECK(poly.distance(pts[static_cast<std::size_t>(i)]) < 1e-9);
      // Arc positions step by L/N (modulo the length).
      const double a = poly.project(pts[static_cast<std::size_t>(i)]),
                   b = poly.project(pts[static_cast<std::size_t>((i + 1) % N)]);
      const double d = std::fmod(b - a + 2 * poly.length(), poly.length());
      CHECK(d == doctest::Approx(step).epsilon(1e-6));
    }
    Eigen::VectorXd uv(2);
    std::vector<std::uint8_t> valid(1);
    w->project_markers(uv, valid);
    double dist = 0;
    const double at = poly.project(Point(uv(0), uv(1)), &dist);
    CHECK(dist < 8.0);  // the marker is painted 3 mm from the edge
    CHECK((pts.front() - poly.at(at)).norm() < 1e-9);
  }
}

TEST_CASE("sim.outline: a bent beam's centre line, end to end, equally spaced, centred between the sides") {
  auto w = std::make_shared<ElasticWorld>(plain_beam());
  w->start();
  SimOutline t(
      simtest::context(SimOutline::params(), {{"count", std::int64_t{24}}, {"outline", std::string("open")}}, w.get()));
  softservo::PointSet s;
  t.init(nullptr, {0.0, softservo::Vector()}, s);
  for (int step = 0; step <= 5; ++step) {
    CAPTURE(step);
    if (step > 0) {
      Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
      T.translate(Eigen::Vector3d(-0.004 * step, 0, 0.01 * step));
      w->body().set_grasp_motion(0, T);
      REQUIRE(w->body().solve().converged);
      t.track(nullptr, {0.0, softservo::Vector()}, s);
    }
    REQUIRE(s.all_valid());
    Points outline;
    REQUIRE(w->true_outline(outline));
    softservo::outline::Polyline poly;
    poly.assign(outline, true);
    const int N = s.size();
    // End to end: the first end is the clamped one (smaller u), both ends on the outline.
    CHECK(s.uv(0) < s.uv(2 * (N - 1)));
    CHECK(poly.distance(Point(s.uv(0), s.uv(1))) < 1e-6);
    CHECK(poly.distance(Point(s.uv(2 * N - 2), s.uv(2 * N - 1))) < 1e-6);
    double min_step = 1e9, max_step = 0;
    for (int i = 0; i + 1 < N; ++i) {
      const double d = (s.uv.segment<2>(2 * i + 2) - s.uv.segment<2>(2 * i)).norm();
      min_step = std::min(min_step, d);
      max_step = std::max(max_step, d);
    }
    CHECK(max_step - min_step < 0.05 * max_step);
    // Interior points more than a band width (~30 px) from the ends: the
    // normal chord's two ends are equally far.
    for (int i = 1; i + 1 < N; ++i) {
      if (i * max_step < 40 || (N - 1 - i) * max_step < 40) continue;
      const Point p(s.uv(2 * i), s.uv(2 * i + 1));
      Point tau = Point(s.uv(2 * i + 2), s.uv(2 * i + 3)) - Point(s.uv(2 * i - 2), s.uv(2 * i - 1));
      tau.normalize();
      const Point n(-tau.y(), tau.x());
      double ta = 0, tb = 0;
      int sa = 0, sb = 0;
      REQUIRE(poly.ray(p, n, ta, sa));
      REQUIRE(poly.ray(p, -n, tb, sb));
      CHECK(std::abs(ta - tb) < 0.5);
    }
  }
}

TEST_CASE("plain backdrop: one grey level (or colour) behind the body, supports covered, default images unchanged") {
  WorldConfig cfg;  // the default scene: clamping fixture at x+, a gripper at x-
  cfg.camera.intensity_noise = 0.0;
  cfg.render.threads = 1;
  cfg.body.table.enabled = true;
  cfg.body.table.height = cfg.body.origin.z();
  ElasticWorld table(cfg);
  cfg.render.backdrop = Backdrop::Plain;
  ElasticWorld plain(cfg);
  cfg.render.color = true;
  ElasticWorld colour(cfg);
  cv::Mat a, b, c;
  table.render(a);
  plain.render(b);
  colour.render(c);
  // The default backdrop: the table's ~100 ± 10 grey; plain: level 25 wherever the body and the gripper are not.
  long plain_px = 0, grey_px = 0;
  for (int r = 0; r < b.rows; ++r)
    for (int col = 0; col < b.cols; ++col) {
      const int v = b.at<std::uint8_t>(r, col);
      plain_px += v == 25;
      grey_px += v > 40 && v < 160 && a.at<std::uint8_t>(r, col) == v;  // gripper jaws: the same in both
      if (v == 25 && a.at<std::uint8_t>(r, col) != 25) {                // backdrop (not a dark marker on the body)
        const cv::Vec3b bgr = c.at<cv::Vec3b>(r, col);
        CHECK(bgr == cv::Vec3b(150, 80, 35));
      }
    }
  CHECK(plain_px > b.total() / 2);
  CHECK(grey_px > 200);
  // The fixture and the table (supports) are under the cloth; the jaws (not supports) stay grey.
  long table_level = 0;
  for (int r = 0; r < a.rows; ++r)
    for (int col = 0; col < a.cols; ++col) table_level += a.at<std::uint8_t>(r, col) == 25;
  CHECK(table_level < 100);
}

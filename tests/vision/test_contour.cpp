// The `contour` tracker on rendered scenes against the true outline
// (sim.outline, the exact projected silhouette): closed outlines of the
// sponge at rest and squeezed, with and without the grippers hiding part of
// it, under camera roll (0°, 30°, 170°) and vertex jitter (0, 0.5, 2 px),
// at N = 16, 64, 200; the centre line of the S-bent beam at N = 8, 24, 50;
// the order of the points (counter-clockwise, equal arc length, a start on
// the same material point); what happens where the grippers occlude the
// outline (invalid, or bridged); errors at init.
//
// The stated accuracy (docs/simulator.md): without jitter every valid point
// lies within 1.25 px of the true outline (the corners, rounded by the
// σ = 1 px smoothing) and the RMS is within 0.35 px; with the rendered
// vertices jittered by σ_j, within 1.25 + 3.5 σ_j px and 0.35 + 1.1 σ_j px
// (the rendered silhouette itself moves that much). Set
// SOFTSERVO_CONTOUR_FIGURES=DIR to get the overlays as PNGs.
#include "contour_scenes.hpp"

#include <softservo/error.hpp>

#include <doctest/doctest.h>

#include <opencv2/imgproc.hpp>

#include <cmath>
#include <string>

using namespace contour_test;
using softservo::PointSet;
using softservo::Vector;
using softservo::outline::Point;
using softservo::outline::Points;
using softservo::outline::Polyline;
using softservo::trackers::ContourTracker;

namespace {

struct Run {
  std::unique_ptr<softservo::sim::ElasticWorld> world;
  std::unique_ptr<ContourTracker> tracker;
  std::unique_ptr<softservo::sim::SimOutline> truth;
  PointSet s, t;
  softservo::Frame frame;
  Points outline;
  Polyline poly;
};

void step(Run& r, const SceneOptions& o, double amount, bool first) {
  deform(*r.world, o, amount);
  r.world->render(r.frame.image);
  ++r.frame.index;
  r.frame.t += 1.0 / 30;
  const softservo::TrackContext ctx{r.frame.t, Vector()};
  if (first) {
    r.tracker->init(&r.frame, ctx, r.s);
    r.truth->init(&r.frame, ctx, r.t);
  } else {
    r.tracker->track(&r.frame, ctx, r.s);
    r.truth->track(&r.frame, ctx, r.t);
  }
  REQUIRE(r.world->true_outline(r.outline));
  r.poly.assign(r.outline, true);
}

Run start(const SceneOptions& o, std::map<std::string, softservo::Value> tracker = {},
          std::map<std::string, softservo::Value> truth = {}) {
  Run r;
  r.world = make_world(o);
  r.tracker =
      std::make_unique<ContourTracker>(context(ContourTracker::params(), tracker_settings(o, std::move(tracker))));
  if (o.beam) truth["outline"] = std::string("open");
  if (!truth.count("count")) truth["count"] = std::int64_t{r.tracker->point_count()};
  r.truth =
      std::make_unique<softservo::sim::SimOutline>(context(softservo::sim::SimOutline::params(), truth, r.world.get()));
  r.frame.index = -1;
  step(r, o, 0.0, true);
  return r;
}

// Pixels where the grippers are: the scene rendered with and without them
// (same seed, same frame: everything else is the same bits).
cv::Mat gripper_mask(const SceneOptions& o, double amount) {
  SceneOptions with = o, without = o;
  with.grippers = true;
  without.grippers = false;
  auto a = make_world(with), b = make_world(without);
  deform(*a, with, amount);
  deform(*b, without, amount);
  cv::Mat ia, ib, diff, grey;
  a->render(ia);
  b->render(ib);
  cv::absdiff(ia, ib, diff);
  if (diff.channels() == 3)
    cv::cvtColor(diff, grey, cv::COLOR_BGR2GRAY);
  else
    grey = diff;
  return grey > 0;
}

// Distance from p to the nearest gripper pixel (a brute-force window search).
double distance_to_mask(const cv::Mat& mask, const Point& p, int reach = 30) {
  double best = 1e9;
  const int x0 = static_cast<int>(p.x()), y0 = static_cast<int>(p.y());
  for (int y = std::max(0, y0 - reach); y <= std::min(mask.rows - 1, y0 + reach); ++y)
    for (int x = std::max(0, x0 - reach); x <= std::min(mask.cols - 1, x0 + reach); ++x)
      if (mask.at<std::uint8_t>(y, x)) best = std::min(best, std::hypot(x - p.x(), y - p.y()));
  return best;
}

double arc_step_error(const PointSet& s, const Polyline& traced) {
  // |arc position step − L/N|, worst over the points, on the tracker's own outline.
  const int N = s.size();
  const double L = traced.length();
  double worst = 0;
  for (int i = 0; i < N; ++i) {
    const double a = traced.project(Point(s.uv(2 * i), s.uv(2 * i + 1)));
    const double b = traced.project(Point(s.uv(2 * ((i + 1) % N)), s.uv(2 * ((i + 1) % N) + 1)));
    worst = std::max(worst, std::abs(std::fmod(b - a + 2 * L, L) - L / N));
  }
  return worst;
}

}  // namespace

TEST_CASE("contour: the unoccluded sponge's outline within 1.25 px of the true one (RMS 0.35), any N and roll") {
  for (double roll : {0.0, 30.0, 170.0})
    for (int N : {16, 64, 200}) {
      CAPTURE(roll);
      CAPTURE(N);
      SceneOptions o;
      o.grippers = false;
      o.dot = true;
      o.roll_deg = roll;
      Run r =
          start(o, {{"start", std::string("dot")}, {"count", std::int64_t{N}}}, {{"start_marker", std::int64_t{0}}});
      for (int k = 0; k <= 5; ++k) {
        CAPTURE(k);
        if (k > 0) step(r, o, 0.2 * k, false);
        const Agreement a = agreement(r.s, r.poly);
        CHECK(a.invalid == 0);
        CHECK(a.max <= 1.25);
        CHECK(a.rms <= 0.35);
        // Counter-clockwise on screen, equally spaced along the traced outline,
        // starting (start = "dot") where the truth starts, within the outline's 1.25 px.
        Points pts;
        for (int i = 0; i < N; ++i) pts.emplace_back(r.s.uv(2 * i), r.s.uv(2 * i + 1));
        CHECK(softservo::outline::screen_area(pts) > 0);
        Polyline traced;
        traced.assign(r.tracker->traced_outline(), true);
        CHECK(arc_step_error(r.s, traced) < 1e-6 * traced.length());
        CHECK((r.s.uv.head<2>() - r.t.uv.head<2>()).norm() <= 1.25);
        if (roll == 30.0 && N == 64 && (k == 0 || k == 5))
          maybe_write(k == 0 ? "contour_sponge_start" : "contour_sponge_squeezed",
                      overlay(r.frame.image, r.outline, r.s));
      }
    }
}

TEST_CASE("contour: with the rendered vertices jittered by σ, within 1.25 + 3.5σ px (RMS 0.35 + 1.1σ)") {
  for (double jitter : {0.5, 2.0}) {
    CAPTURE(jitter);
    SceneOptions o;
    o.grippers = false;
    o.noise_px = jitter;
    o.intensity_noise = 2.0;
    o.roll_deg = 30.0;
    Run r = start(o);
    for (int k = 0; k <= 5; ++k) {
      if (k > 0) step(r, o, 0.2 * k, false);
      const Agreement a = agreement(r.s, r.poly);
      CHECK(a.invalid == 0);
      CHECK(a.max <= 1.25 + 3.5 * jitter);
      CHECK(a.rms <= 0.35 + 1.1 * jitter);
    }
  }
}

TEST_CASE("contour: where the grippers hide the outline its points are invalid, and only there") {
  for (double roll : {0.0, 30.0, 170.0}) {
    CAPTURE(roll);
    SceneOptions o;
    o.roll_deg = roll;
    Run r = start(o);
    for (int k = 0; k <= 5; ++k) {
      CAPTURE(k);
      if (k > 0) step(r, o, 0.2 * k, false);
      const Agreement a = agreement(r.s, r.poly);
      // Every valid point is the object's own edge: on the true outline.
      CHECK(a.max <= 1.25);
      CHECK(a.rms <= 0.35);
      // The free long sides stay: at least a quarter of the points.
      CHECK(a.valid >= r.s.size() / 4);
      CHECK(a.invalid > 0);
      // Every invalid point is next to a gripper (within probe + 2σ + 2 px).
      const cv::Mat grip = gripper_mask(o, 0.2 * k);
      double farthest = 0;
      for (int i = 0; i < r.s.size(); ++i)
        if (!r.s.valid[static_cast<std::size_t>(i)])
          farthest = std::max(farthest, distance_to_mask(grip, Point(r.s.uv(2 * i), r.s.uv(2 * i + 1))));
      CHECK(farthest <= 3.0 + 2.0 + 2.0);
      CHECK(r.tracker->log_columns() == std::vector<std::string>{"occluded", "perimeter"});
      Vector log(2);
      r.tracker->log_values(log);
      CHECK(log(0) == a.invalid);
      if (roll == 30.0 && (k == 0 || k == 5))
        maybe_write(k == 0 ? "contour_grippers_start" : "contour_grippers_squeezed",
                    overlay(r.frame.image, r.outline, r.s));
    }
  }
}

TEST_CASE(
    "contour: occlusion = \"bridge\" keeps every point valid: on the true outline or on a chord across an occlusion") {
  SceneOptions o;
  o.roll_deg = 30.0;
  Run r = start(o, {{"occlusion", std::string("bridge")}});
  for (int k = 0; k <= 5; ++k) {
    CAPTURE(k);
    if (k > 0) step(r, o, 0.2 * k, false);
    CHECK(r.s.all_valid());
    Vector log(2);
    r.tracker->log_values(log);
    const int bridged = static_cast<int>(log(0));
    CHECK(bridged > 0);
    // Off the true outline: only the points on chords, and a chord runs
    // over the object or the grippers (between two visible ends), never
    // out over the backdrop.
    const cv::Mat grip = gripper_mask(o, 0.2 * k);
    std::vector<cv::Point2f> truth;
    for (const auto& p : r.outline) truth.emplace_back(static_cast<float>(p.x()), static_cast<float>(p.y()));
    int off = 0;
    for (int i = 0; i < r.s.size(); ++i) {
      const Point p(r.s.uv(2 * i), r.s.uv(2 * i + 1));
      if (r.poly.distance(p) <= 1.25) continue;
      ++off;
      const double inside =
          cv::pointPolygonTest(truth, cv::Point2f(static_cast<float>(p.x()), static_cast<float>(p.y())), true);
      CHECK((inside >= -1.25 || distance_to_mask(grip, p) <= 2.0));
    }
    CHECK(off <= bridged);
    if (k == 5) maybe_write("contour_bridge_squeezed", overlay(r.frame.image, r.outline, r.s));
  }
}

TEST_CASE("contour: start = \"alignment\" returns to the same place when the deformation is undone") {
  for (double roll : {0.0, 170.0}) {
    CAPTURE(roll);
    SceneOptions o;
    o.grippers = false;
    o.roll_deg = roll;
    Run r = start(o);
    const Eigen::Vector2d s0 = r.s.uv.head<2>();
    for (int k = 1; k <= 20; ++k) step(r, o, k <= 10 ? 0.1 * k : 0.1 * (20 - k), false);
    CHECK((r.s.uv.head<2>() - s0).norm() < 0.5);
  }
}

TEST_CASE("contour: the bent beam's centre line within 1.5 px of the true one, end to end, any N") {
  for (int N : {8, 24, 50})
    for (bool grippers : {false, true}) {
      CAPTURE(N);
      CAPTURE(grippers);
      SceneOptions o;
      o.beam = true;
      o.grippers = grippers;
      Run r = start(o, {{"count", std::int64_t{N}}});
      for (int k = 0; k <= 5; ++k) {
        CAPTURE(k);
        if (k > 0) step(r, o, 0.2 * k, false);
        // Unoccluded: point by point (the same ends, the same spacing). With
        // the gripper on the held end the visible line ends elsewhere, so its
        // spacing differs: each valid point against the true line instead.
        Points truth_line;
        for (int i = 0; i < N; ++i) truth_line.emplace_back(r.t.uv(2 * i), r.t.uv(2 * i + 1));
        Polyline truth;
        truth.assign(truth_line, false);
        double worst = 0;
        int valid = 0;
        for (int i = 0; i < N; ++i)
          if (r.s.valid[static_cast<std::size_t>(i)]) {
            ++valid;
            const Point p(r.s.uv(2 * i), r.s.uv(2 * i + 1));
            worst =
                std::max(worst, grippers ? truth.distance(p) : (p - truth_line[static_cast<std::size_t>(i)]).norm());
          }
        CHECK(worst <= 1.5);
        CHECK(r.s.uv(0) < r.s.uv(2 * N - 2));  // from the clamped end (smaller u)
        if (!grippers)
          CHECK(valid == N);
        else
          CHECK(valid >= N * 3 / 4);  // the gripper covers the held end only
        if ((N == 24 || N == 50) && (k == 0 || k == 5))
          maybe_write(std::string(k == 0 ? "contour_beam_start" : "contour_beam_bent") + (grippers ? "_gripper" : "") +
                          std::to_string(N),
                      overlay(r.frame.image, r.outline, r.s));
      }
    }
}

TEST_CASE("contour: a frame without the object leaves every point invalid; the next one resumes") {
  SceneOptions o;
  o.grippers = false;
  Run r = start(o);
  const PointSet before = r.s;
  softservo::Frame empty;
  empty.image = cv::Mat(r.frame.image.size(), r.frame.image.type(), cv::Scalar(150, 80, 35));  // the cloth alone
  empty.index = r.frame.index + 1;
  r.tracker->track(&empty, {0.0, Vector()}, r.s);
  for (auto v : r.s.valid) CHECK(v == 0);
  CHECK(r.s.uv == before.uv);  // kept where they were
  r.frame.index = empty.index;
  step(r, o, 0.1, false);
  CHECK(r.s.all_valid());
  CHECK(agreement(r.s, r.poly).max <= 1.25);
}

TEST_CASE("contour: errors at init say what is wrong") {
  SceneOptions o;
  o.grippers = false;
  auto w = make_world(o);
  softservo::Frame f;
  w->render(f.image);
  f.index = 0;
  PointSet s;
  const auto make = [&](std::map<std::string, softservo::Value> over) {
    return ContourTracker(context(ContourTracker::params(), tracker_settings(o, std::move(over))));
  };
  {
    auto t = make({});
    CHECK_THROWS_WITH_AS(t.init(nullptr, {0.0, Vector()}, s), doctest::Contains("needs a camera"), softservo::Error);
  }
  {
    auto t = make({});
    softservo::Frame grey;
    cv::cvtColor(f.image, grey.image, cv::COLOR_BGR2GRAY);
    CHECK_THROWS_WITH_AS(t.init(&grey, {0.0, Vector()}, s), doctest::Contains("needs a colour camera"),
                         softservo::Error);
  }
  {
    auto t = make({{"threshold", std::int64_t{250}}});
    CHECK_THROWS_WITH_AS(t.init(&f, {0.0, Vector()}, s), doctest::Contains("no object in the first frame"),
                         softservo::Error);
  }
  {
    auto t = make({{"start", std::string("dot")}});  // no dot painted on this sponge
    CHECK_THROWS_WITH_AS(t.init(&f, {0.0, Vector()}, s), doctest::Contains("no dark dot"), softservo::Error);
  }
  CHECK_THROWS_WITH_AS(make({{"outline", std::string("open")}, {"start", std::string("dot")}}),
                       doctest::Contains("closed outlines"), softservo::ConfigError);
}

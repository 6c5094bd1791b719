// The pieces under the trackers: dot detection, assignment, point order,
// initial points from the config, and readable init errors.
#include "assignment.hpp"
#include "blob_detector.hpp"
#include "initial_points.hpp"
#include "lucas_kanade.hpp"
#include "markers.hpp"
#include "vision_support.hpp"

#include <doctest/doctest.h>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

using namespace softservo;
using namespace softservo::trackers;
using namespace vision_test;

TEST_CASE("blob detector: sub-pixel centroids, size filters, dots cut by the edge are dropped") {
  cv::Mat img = random_texture(cv::Size(320, 240), 11);
  const std::vector<cv::Point2d> dots = {{40.3, 50.8}, {160.55, 120.1}, {250.9, 200.45}};
  for (const auto& d : dots) draw_dot(img, d, 4.0);
  draw_dot(img, {1.5, 100.0}, 4.0);     // cut by the left edge
  draw_dot(img, {100.0, 180.0}, 30.0);  // too large: a shadow, not a marker
  BlobDetector det;
  std::vector<Blob> out;
  out.reserve(64);
  det.reserve(img.cols, img.rows, 64);
  REQUIRE(det.detect(img, {}, out) == 3);
  for (const auto& d : dots) {
    double best = 1e9;
    for (const auto& b : out) best = std::min(best, std::hypot(b.u - d.x, b.v - d.y));
    CHECK(best < 0.03);
  }
  // A region of interest finds only what lies inside it.
  CHECK(det.detect(img, cv::Rect(130, 90, 60, 60), out) == 1);
  CHECK(std::abs(out[0].u - 160.55) < 0.03);
  // Bright polarity on the inverted image finds the same dots.
  cv::Mat inv = 255 - img;
  BlobOptions bo;
  bo.polarity = BlobOptions::Polarity::Bright;
  bo.threshold = 255 - 70;
  BlobDetector bright(bo);
  CHECK(bright.detect(inv, {}, out) == 3);
}

TEST_CASE("blob detector: coloured dots") {
  cv::Mat img(200, 200, CV_8UC3, cv::Scalar(120, 140, 130));
  cv::circle(img, cv::Point(50, 60), 5, cv::Scalar(0, 0, 230), -1);
  cv::circle(img, cv::Point(140, 120), 5, cv::Scalar(230, 0, 0), -1);  // blue: not ours
  BlobOptions bo;
  bo.polarity = BlobOptions::Polarity::Color;
  bo.color = cv::Vec3d(0, 0, 230);
  BlobDetector det(bo);
  std::vector<Blob> out;
  REQUIRE(det.detect(img, {}, out) == 1);
  CHECK(std::abs(out[0].u - 50) < 0.01);
  CHECK(std::abs(out[0].v - 60) < 0.01);
}

TEST_CASE("assignment is the minimum-cost matching (against brute force)") {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> U(0, 10);
  Assignment a;
  a.reserve(5, 7);
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 1 + trial % 5, m = n + trial % 3;
    std::vector<double> c(n * m);
    for (auto& x : c) x = U(rng);
    std::vector<int> match(n);
    const double got = a.solve(c.data(), n, m, match.data());
    // Distinct columns and the reported total.
    std::vector<int> sorted = match;
    std::sort(sorted.begin(), sorted.end());
    CHECK(std::adjacent_find(sorted.begin(), sorted.end()) == sorted.end());
    double sum = 0;
    for (int i = 0; i < n; ++i) sum += c[i * m + match[i]];
    CHECK(sum == doctest::Approx(got));
    // Brute force over column permutations.
    std::vector<int> cols(m);
    std::iota(cols.begin(), cols.end(), 0);
    double best = 1e18;
    do {
      double s = 0;
      for (int i = 0; i < n; ++i) s += c[i * m + cols[i]];
      best = std::min(best, s);
    } while (std::next_permutation(cols.begin(), cols.end()));
    CHECK(got == doctest::Approx(best));
  }
}

TEST_CASE("points found in the first frame are sorted in the documented order") {
  std::vector<cv::Point2d> p = {{300, 52}, {100, 48}, {200, 50}, {150, 200}, {50, 205}};
  sort_points(p, "rows", 10);
  // Row 1 (v ≈ 50) left to right, then row 2 (v ≈ 200) left to right.
  CHECK(p[0].x == 100);
  CHECK(p[1].x == 200);
  CHECK(p[2].x == 300);
  CHECK(p[3].x == 50);
  CHECK(p[4].x == 150);
  sort_points(p, "u", 10);
  CHECK(p[0].x == 50);
  sort_points(p, "v", 10);
  CHECK(p[0].y == 48);
  sort_points(p, "columns", 10);
  CHECK(p[0].x == 50);
  CHECK_THROWS_AS(sort_points(p, "spiral", 10), ConfigError);
}

TEST_CASE("trackers: initial points from the config, counts checked, readable errors") {
  cv::Mat img = random_texture(cv::Size(320, 240), 2);
  draw_dot(img, {100.2, 80.7}, 4.5);
  draw_dot(img, {220.6, 150.3}, 4.5);
  Frame f{img, 0.0, 0};
  PointSet s;
  const Eigen::VectorXd x = Eigen::VectorXd::Zero(0);
  const TrackContext ctx{0.0, x};

  SUBCASE("markers snaps config points to their dots") {
    MarkerTracker tr(context_for(MarkerTracker::params(), {{"initial_points", Rows{{221.0, 150.0}, {101.0, 81.0}}}}));
    tr.init(&f, ctx, s);
    REQUIRE(s.size() == 2);
    CHECK(s.all_valid());
    CHECK(s.uv[0] == doctest::Approx(220.6).epsilon(1e-3));
    CHECK(s.uv[2] == doctest::Approx(100.2).epsilon(1e-3));
  }
  SUBCASE("a wrong count is refused with both numbers") {
    LucasKanadeTracker tr(context_for(LucasKanadeTracker::params(), {{"count", std::int64_t{3}}}));
    try {
      tr.init(&f, ctx, s);
      FAIL("init accepted 2 markers for count = 3");
    } catch (const Error& e) {
      CHECK(std::string(e.what()).find("found 2 markers, expected 3") != std::string::npos);
    }
  }
  SUBCASE("no frame, no initial points: a reason, not a crash") {
    MarkerTracker tr(context_for(MarkerTracker::params()));
    CHECK_THROWS_AS(tr.init(nullptr, ctx, s), Error);
  }
  SUBCASE("an even LK window is refused at construction") {
    CHECK_THROWS_AS(LucasKanadeTracker(context_for(LucasKanadeTracker::params(), {{"window", std::int64_t{20}}})),
                    ConfigError);
  }
  SUBCASE("the same frame twice is not tracked twice") {
    LucasKanadeTracker tr(context_for(LucasKanadeTracker::params()));
    tr.init(&f, ctx, s);
    const Eigen::VectorXd before = s.uv;
    s.uv.setConstant(-1);  // if track() worked on the held frame it would overwrite this
    tr.track(&f, ctx, s);
    CHECK(s.uv[0] == -1);
    (void)before;
  }
}

TEST_CASE("every tracker parameter is documented") {
  for (const auto& specs : {LucasKanadeTracker::params(), MarkerTracker::params()})
    for (const auto& p : specs) {
      INFO(p.name());
      CHECK(!p.doc().empty());
      if (p.default_value()) CHECK(p.check(*p.default_value()).empty());
    }
}

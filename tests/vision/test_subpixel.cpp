// Sub-pixel accuracy of both trackers on a textured image with dots moved by
// a known sub-pixel translation and by a rotation (cv::warpAffine).
#include "lucas_kanade.hpp"
#include "markers.hpp"
#include "vision_support.hpp"

#include <doctest/doctest.h>
#include <opencv2/imgproc.hpp>

#include <cmath>

using namespace softservo;
using namespace vision_test;

namespace {

const Eigen::VectorXd kNoX = Eigen::VectorXd::Zero(0);
const std::vector<cv::Point2d> kDots = {
    {150.3, 120.7}, {320.0, 240.0}, {480.6, 130.2}, {200.25, 360.5}, {450.8, 370.1}};

cv::Mat scene() {
  cv::Mat img = random_texture(cv::Size(640, 480), 3);
  for (const auto& d : kDots) draw_dot(img, d, 4.5);
  return img;
}

cv::Point2d apply(const cv::Mat& A, cv::Point2d p) {
  return {A.at<double>(0, 0) * p.x + A.at<double>(0, 1) * p.y + A.at<double>(0, 2),
          A.at<double>(1, 0) * p.x + A.at<double>(1, 1) * p.y + A.at<double>(1, 2)};
}

// Tracks from the scene to its warp by A in `steps` equal steps of the
// motion (LK needs frame-to-frame motion within its pyramid's reach) and
// returns the largest error of the final points against A applied to the
// initial ones.
double warp_error(Tracker& tr, const cv::Mat& A_full, int steps) {
  const cv::Mat base = scene();
  Frame f{base, 0.0, 0};
  PointSet s;
  const TrackContext ctx{0.0, kNoX};
  tr.init(&f, ctx, s);
  REQUIRE(s.all_valid());
  const Eigen::VectorXd s0 = s.uv;
  // A_full = [R | t]; step j applies the rotation angle and translation scaled by j/steps.
  const double angle = std::atan2(A_full.at<double>(1, 0), A_full.at<double>(0, 0));
  const cv::Point2d c(319.5, 239.5);
  cv::Mat A;
  for (int j = 1; j <= steps; ++j) {
    const double a = angle * j / steps;
    A = cv::getRotationMatrix2D(c, a * 180 / CV_PI, 1.0);
    A.at<double>(0, 2) += A_full.at<double>(0, 2) * j / steps;
    A.at<double>(1, 2) += A_full.at<double>(1, 2) * j / steps;
    Frame g;
    // Warp the base image (not the previous warp): no resampling build-up.
    cv::warpAffine(base, g.image, A, base.size(), cv::INTER_CUBIC, cv::BORDER_REFLECT);
    g.index = j;
    g.t = j / 30.0;
    tr.track(&g, ctx, s);
  }
  double worst = 0;
  for (int i = 0; i < s.size(); ++i) {
    REQUIRE(s.valid[i]);
    const cv::Point2d want = apply(A, {s0[2 * i], s0[2 * i + 1]});
    worst = std::max(worst, std::hypot(s.uv[2 * i] - want.x, s.uv[2 * i + 1] - want.y));
  }
  return worst;
}

cv::Mat translation(double tx, double ty) { return (cv::Mat_<double>(2, 3) << 1, 0, tx, 0, 1, ty); }
cv::Mat rotation(double deg) {
  cv::Mat A = cv::getRotationMatrix2D(cv::Point2f(319.5f, 239.5f), deg, 1.0);
  A.convertTo(A, CV_64F);
  A.at<double>(0, 2) -= 0;  // about the image centre; translation part is the rotation's own
  return A;
}

}  // namespace

TEST_CASE("lucas_kanade is sub-pixel accurate on translated and rotated textures") {
  SUBCASE("dots, translation (2.37, -1.61) px") {
    trackers::LucasKanadeTracker tr(context_for(trackers::LucasKanadeTracker::params()));
    const double e = warp_error(tr, translation(2.37, -1.61), 1);
    MESSAGE("LK dots, translation: max error ", e, " px");
    CHECK(e < 0.05);
  }
  SUBCASE("dots, rotation 4 degrees about the centre, in 4 steps") {
    trackers::LucasKanadeTracker tr(context_for(trackers::LucasKanadeTracker::params()));
    const double e = warp_error(tr, rotation(4.0), 4);
    MESSAGE("LK dots, rotation: max error ", e, " px");
    CHECK(e < 0.1);
  }
  SUBCASE("texture points (no dots), translation, no refinement") {
    Rows initial = {{100.0, 100.0}, {250.5, 300.25}, {400.0, 200.0}, {520.0, 380.0}, {300.0, 80.0}};
    trackers::LucasKanadeTracker tr(context_for(trackers::LucasKanadeTracker::params(),
                                                {{"initial_points", initial}, {"refine", std::string("none")}}));
    const double e = warp_error(tr, translation(1.73, 2.41), 1);
    MESSAGE("LK texture, translation: max error ", e, " px");
    CHECK(e < 0.1);
  }
  SUBCASE("texture points, rotation 3 degrees, no refinement") {
    Rows initial = {{100.0, 100.0}, {250.5, 300.25}, {400.0, 200.0}, {520.0, 380.0}, {300.0, 80.0}};
    trackers::LucasKanadeTracker tr(context_for(trackers::LucasKanadeTracker::params(),
                                                {{"initial_points", initial}, {"refine", std::string("none")}}));
    const double e = warp_error(tr, rotation(3.0), 3);
    MESSAGE("LK texture, rotation: max error ", e, " px");
    CHECK(e < 0.1);
  }
}

TEST_CASE("markers is sub-pixel accurate on translated and rotated dots") {
  SUBCASE("translation") {
    trackers::MarkerTracker tr(context_for(trackers::MarkerTracker::params()));
    const double e = warp_error(tr, translation(2.37, -1.61), 1);
    MESSAGE("markers, translation: max error ", e, " px");
    CHECK(e < 0.05);
  }
  SUBCASE("rotation") {
    trackers::MarkerTracker tr(context_for(trackers::MarkerTracker::params()));
    const double e = warp_error(tr, rotation(4.0), 4);
    MESSAGE("markers, rotation: max error ", e, " px");
    CHECK(e < 0.05);
  }
}

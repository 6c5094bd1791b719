// Camera model vs OpenCV, rendered images: markers where they project,
// hidden markers, frame holding, deferred frames; writes sim_frame*.png into
// the build dir.
#include "sim_test_util.hpp"

#include <doctest/doctest.h>

#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cstdint>
#include <cstdio>
#include <memory>
#include <utility>

using namespace softservo::sim;

namespace {

// Dark blobs (markers) of an image: centroids of connected components below
// the threshold.
std::vector<Eigen::Vector2d> dark_blobs(const cv::Mat& img, int threshold = 55) {
  cv::Mat grey = img;
  if (img.channels() == 3) cv::cvtColor(img, grey, cv::COLOR_BGR2GRAY);
  cv::Mat mask = grey < threshold, labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8, CV_32S);
  std::vector<Eigen::Vector2d> out;
  for (int i = 1; i < n; ++i)
    if (stats.at<int>(i, cv::CC_STAT_AREA) >= 3)
      out.emplace_back(centroids.at<double>(i, 0), centroids.at<double>(i, 1));
  return out;
}

double nearest(const std::vector<Eigen::Vector2d>& pts, const Eigen::Vector2d& p) {
  double best = 1e9;
  for (const auto& q : pts) best = std::min(best, (q - p).norm());
  return best;
}

}  // namespace

TEST_CASE("projections match cv::projectPoints to 1e-9 px (roll, distortion)") {
  for (double roll : {0.0, 30.0, -75.0}) {
    CameraConfig c;
    c.roll_deg = roll;
    c.distortion = {-0.12, 0.05, 0.001, -0.0015, 0.01};
    c.cx = 322.3;
    c.fy = 790.0;
    PinholeCamera cam(c);
    cv::Mat R, rvec, tvec;
    cv::eigen2cv(cam.R(), R);
    cv::Rodrigues(R, rvec);
    cv::eigen2cv(cam.t(), tvec);
    const cv::Matx33d K(c.fx, 0, c.cx, 0, c.fy, c.cy, 0, 0, 1);
    const std::vector<double> D(c.distortion.begin(), c.distortion.end());
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> u(-0.05, 0.05);
    std::vector<cv::Point3d> X;
    for (int i = 0; i < 50; ++i) X.emplace_back(c.look_at.x() + u(rng), c.look_at.y() + u(rng), c.look_at.z() + u(rng));
    std::vector<cv::Point2d> uv;
    cv::projectPoints(X, rvec, tvec, K, D, uv);
    double worst = 0;
    for (std::size_t i = 0; i < X.size(); ++i) {
      Eigen::Vector2d p;
      REQUIRE(cam.project(Eigen::Vector3d(X[i].x, X[i].y, X[i].z), p));
      worst = std::max(worst, std::hypot(p.x() - uv[i].x, p.y() - uv[i].y));
    }
    CAPTURE(roll);
    CHECK(worst < 1e-9);
  }
}

TEST_CASE("camera pose: look-at centre projects to the principal point; roll turns the image") {
  CameraConfig c;
  PinholeCamera cam(c);
  Eigen::Vector2d p;
  REQUIRE(cam.project(c.look_at, p));
  CHECK(p.x() == doctest::Approx(c.cx));
  CHECK(p.y() == doctest::Approx(c.cy));
  // +x world appears to the right at roll 0.
  REQUIRE(cam.project(c.look_at + Eigen::Vector3d(0.01, 0, 0), p));
  CHECK(p.x() > c.cx + 1);
  CHECK(std::abs(p.y() - c.cy) < 1e-6);
  c.roll_deg = 90;
  PinholeCamera rolled(c);
  REQUIRE(rolled.project(c.look_at + Eigen::Vector3d(0.01, 0, 0), p));
  CHECK(std::abs(p.x() - c.cx) < 1e-6);
}

TEST_CASE("rendered marker centroids lie within 0.5 px of their projections at noise 0") {
  for (double roll : {0.0, 30.0}) {
    auto w = simtest::world({{"camera.intensity_noise", 0.0}, {"camera.noise_px", 0.0}, {"camera.roll_deg", roll}});
    SimArm arm(simtest::context(SimArm::params(), {}, w.get()));
    w->start();
    for (int deformed = 0; deformed < 2; ++deformed) {
      if (deformed) {
        for (int k = 0; k < 100; ++k) REQUIRE(arm.command(Eigen::Vector2d(0.04, 0.05), 0.004).is_ok());
        REQUIRE(w->advance(0, 0.004).is_ok());
      }
      cv::Mat img;
      w->render(img);
      REQUIRE(img.type() == CV_8UC1);
      REQUIRE(img.cols == 640);
      REQUIRE(img.rows == 480);
      const auto blobs = dark_blobs(img);
      Eigen::VectorXd uv(2 * w->marker_count());
      std::vector<std::uint8_t> valid(static_cast<std::size_t>(w->marker_count()));
      w->project_markers(uv, valid);
      CHECK(blobs.size() == static_cast<std::size_t>(w->marker_count()));
      double worst = 0;
      for (int i = 0; i < w->marker_count(); ++i) {
        CHECK(valid[static_cast<std::size_t>(i)]);
        worst = std::max(worst, nearest(blobs, uv.segment<2>(2 * i)));
      }
      std::printf("roll %g, %s: worst marker centroid error %.3f px\n", roll, deformed ? "deformed" : "rest", worst);
      CHECK(worst < 0.5);
      if (roll == 0)
        cv::imwrite(std::string(SOFTSERVO_BINARY_DIR) + (deformed ? "/sim_frame_deformed.png" : "/sim_frame_rest.png"),
                    img);
    }
  }
}

TEST_CASE("a hidden marker is neither drawn nor reported valid, then comes back") {
  auto w = simtest::world({{"camera.intensity_noise", 0.0}});
  w->start();
  w->hide_marker(2, 3);
  cv::Mat img;
  w->render(img);
  CHECK(dark_blobs(img).size() == static_cast<std::size_t>(w->marker_count() - 1));
  Eigen::VectorXd uv(2 * w->marker_count());
  std::vector<std::uint8_t> valid(static_cast<std::size_t>(w->marker_count()));
  w->project_markers(uv, valid);
  CHECK_FALSE(valid[2]);
  CHECK(valid[1]);
  for (int k = 0; k < 3; ++k) REQUIRE(w->advance(0, 0.004).is_ok());
  w->project_markers(uv, valid);
  CHECK(valid[2]);
  w->render(img);
  CHECK(dark_blobs(img).size() == static_cast<std::size_t>(w->marker_count()));
}

TEST_CASE("a marker outside the image is invalid") {
  auto w = simtest::world({{"camera.cx", 900.0}});  // principal point far right: the scene leaves the image
  w->start();
  Eigen::VectorXd uv(2 * w->marker_count());
  std::vector<std::uint8_t> valid(static_cast<std::size_t>(w->marker_count()));
  w->project_markers(uv, valid);
  for (int i = 0; i < w->marker_count(); ++i) {
    CAPTURE(i);
    CHECK(bool(valid[static_cast<std::size_t>(i)]) == (uv[2 * i] <= 639.5));
  }
  CHECK_FALSE(valid[4]);
}

TEST_CASE("sim.camera renders at its fps and holds the last frame in between") {
  auto w = simtest::world({{"camera.fps", 25.0}});
  SimCamera cam(simtest::context(SimCamera::params(), {}, w.get()));
  w->start();
  cam.start();
  softservo::Frame f;
  std::int64_t last = -1;
  int changes = 0;
  for (int k = 0; k < 250; ++k) {  // 1 s at 250 Hz
    REQUIRE(cam.grab(k * 0.004, f));
    if (f.index != last) ++changes;
    last = f.index;
    REQUIRE(w->advance(k * 0.004, 0.004).is_ok());
  }
  CHECK(changes == 25);
  CHECK(cam.frames_rendered() == 25);
  CHECK(f.image.cols == cam.width());
}

TEST_CASE("distortion and colour render; texture has corners for Lucas–Kanade") {
  auto w = simtest::world({{"camera.distortion", softservo::Doubles{-0.2, 0.05, 0, 0, 0}}, {"camera.color", true}});
  SimArm arm(simtest::context(SimArm::params(), {}, w.get()));
  w->start();
  cv::Mat img;
  w->render(img);
  REQUIRE(img.type() == CV_8UC3);
  cv::imwrite(std::string(SOFTSERVO_BINARY_DIR) + "/sim_frame_color_distorted.png", img);
  cv::Mat grey;
  cv::cvtColor(img, grey, cv::COLOR_BGR2GRAY);
  std::vector<cv::Point2f> corners;
  cv::goodFeaturesToTrack(grey, corners, 500, 0.01, 5);
  // Many trackable corners on the sponge (the region around the markers).
  Eigen::VectorXd uv(2 * w->marker_count());
  std::vector<std::uint8_t> valid(static_cast<std::size_t>(w->marker_count()));
  w->project_markers(uv, valid);
  int near = 0;
  for (const auto& c : corners)
    if (std::abs(c.y - uv[5]) < 40 && c.x > uv[0] - 20 && c.x < uv[8] + 20) ++near;
  std::printf("corners on the sponge's top face: %d\n", near);
  CHECK(near > 40);
}

TEST_CASE("sim.camera, deferred: every frame is the one of its grab's instant, bit for bit, while the world moves on") {
  // As the host runs it: grab, then the arm and the world step while the
  // frame is drawn, then the pixels are asked for. The reference twin
  // grabs finished frames; both are driven alike, with a camera roll and a
  // hidden marker half-way.
  struct Variant {
    const char* name;
    std::unique_ptr<ElasticWorld> (*world)();
  };
  for (const Variant& v :
       {Variant{"grey, sensor noise", [] { return simtest::world(); }},
        Variant{"colour, distortion",
                [] {
                  return simtest::world(
                      {{"camera.color", true}, {"camera.distortion", softservo::Doubles{-0.2, 0.05, 0, 0, 0}}});
                }},
        Variant{"one render thread", [] {
                  return simtest::world({{"camera.render_threads", std::int64_t{1}}});
                }}}) {
    CAPTURE(v.name);
    auto wa = v.world(), wb = v.world();
    SimArm arm_a(simtest::context(SimArm::params(), {}, wa.get())),
        arm_b(simtest::context(SimArm::params(), {}, wb.get()));
    SimCamera cam_a(simtest::context(SimCamera::params(), {}, wa.get())),
        cam_b(simtest::context(SimCamera::params(), {}, wb.get()));
    wa->start();
    wb->start();
    cam_a.start();
    cam_b.start();
    cam_b.defer_pixels(true);
    softservo::Frame fa, fb;
    std::int64_t last = -1;
    int compared = 0;
    for (int k = 0; k < 150; ++k) {
      const double t = k * 0.004;
      if (k == 70)
        for (ElasticWorld* w : {wa.get(), wb.get()}) {
          w->set_camera_roll(10.0);
          w->hide_marker(1, 40);
        }
      REQUIRE(cam_a.grab(t, fa));
      REQUIRE(cam_b.grab(t, fb));
      REQUIRE(fb.index == fa.index);
      REQUIRE(fb.t == fa.t);
      REQUIRE(fb.image.size() == fa.image.size());
      REQUIRE(fb.image.type() == fa.image.type());
      const Eigen::Vector2d u(0.25 * std::sin(0.05 * k), 0.2);
      for (auto [arm, w] : {std::pair{&arm_a, wa.get()}, std::pair{&arm_b, wb.get()}}) {
        REQUIRE(arm->command(u, 0.004).is_ok());
        REQUIRE(w->advance(t, 0.004).is_ok());
      }
      if (fb.index == last) continue;
      last = fb.index;
      cam_b.finish_pixels();
      CAPTURE(k);
      CHECK(cv::norm(fa.image, fb.image, cv::NORM_INF) == 0);
      ++compared;
    }
    CHECK(compared == 18);
    // Not vacuous: drawn after the steps, the last frame would differ.
    cv::Mat later;
    wb->render(later);
    CHECK(cv::norm(later, fb.image, cv::NORM_INF) > 0);
  }
}

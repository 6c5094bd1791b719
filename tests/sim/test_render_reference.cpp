// The renderer against reference images, and its frame-to-frame cache
// (resting boxes drawn once, only the last frame's rectangle restored)
// against the same renderer redrawing every frame whole.
//
// The references (tests/sim/data/render_*.png) were recorded with the plain
// rasteriser of commit 79ad75f (per-pixel barycentric tests over each
// triangle's bounding box, everything redrawn each frame), before the
// faster one replaced it; re-record them only for an intended change of the
// image, by running this test with SOFTSERVO_RECORD_RENDER_REFERENCE=1 set.
// Tolerance: the faster rasteriser evaluates the same edge functions and
// interpolation in a different order, so a pixel on a triangle edge can
// flip between its two triangles and a grey level can round the other way;
// at most 0.2 % of the pixels may differ, none by more than 40 grey levels
// (an edge pixel that changes sides: sponge against table), and the mean
// absolute difference stays below 0.05 grey levels.
#include "sim_test_util.hpp"

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

using namespace softservo::sim;

namespace {

const std::string kDataDir = std::string(SOFTSERVO_SOURCE_DIR) + "/tests/sim/data/";

struct Difference {
  double differing_fraction = 0;  // of the pixels (any channel)
  int max_abs = 0;                // grey levels
  double mean_abs = 0;            // grey levels, over all pixels and channels
};

Difference difference(const cv::Mat& a, const cv::Mat& b) {
  REQUIRE(a.size() == b.size());
  REQUIRE(a.type() == b.type());
  cv::Mat d;
  cv::absdiff(a, b, d);
  Difference out;
  double mx = 0;
  cv::minMaxLoc(d.reshape(1), nullptr, &mx);
  out.max_abs = static_cast<int>(mx);
  out.mean_abs = cv::mean(d.reshape(1))[0];
  cv::Mat any = d.reshape(1, static_cast<int>(d.total())) > 0;  // one row per pixel, one column per channel
  cv::Mat per_pixel;
  cv::reduce(any, per_pixel, 1, cv::REDUCE_MAX);
  out.differing_fraction = static_cast<double>(cv::countNonZero(per_pixel)) / static_cast<double>(d.total());
  return out;
}

// Records the reference (when asked to) or compares against it.
void check_against_reference(const cv::Mat& img, const std::string& name) {
  const std::string path = kDataDir + name;
  if (std::getenv("SOFTSERVO_RECORD_RENDER_REFERENCE")) {
    REQUIRE(cv::imwrite(path, img));
    std::printf("recorded %s\n", name.c_str());
    return;
  }
  const cv::Mat ref = cv::imread(path, img.channels() == 3 ? cv::IMREAD_COLOR : cv::IMREAD_GRAYSCALE);
  REQUIRE_MESSAGE(!ref.empty(), "missing reference image " << name);
  const Difference d = difference(img, ref);
  std::printf("%-32s differing pixels %.4f %%, max |diff| %d, mean |diff| %.5f\n", name.c_str(),
              100 * d.differing_fraction, d.max_abs, d.mean_abs);
  if (d.max_abs > 0) {  // for a look: this render, and where it differs (x 8) in the build directory
    cv::Mat diff;
    cv::absdiff(img, ref, diff);
    cv::imwrite(std::string(SOFTSERVO_BINARY_DIR) + "/" + name, img);
    cv::imwrite(std::string(SOFTSERVO_BINARY_DIR) + "/diff_" + name, diff * 8);
  }
  CHECK(d.differing_fraction <= 0.002);
  CHECK(d.max_abs <= 40);
  CHECK(d.mean_abs < 0.05);
}

// Moves the arm by `cycles` steps of `v` (m/s) and re-solves.
void move(SimArm& arm, ElasticWorld& w, const Eigen::Vector2d& v, int cycles) {
  for (int k = 0; k < cycles; ++k) {
    REQUIRE(arm.command(v, 0.004).is_ok());
    REQUIRE(w.advance(0, 0.004).is_ok());
  }
}

}  // namespace

TEST_CASE("renders match the reference images: rest, deformed, colour, roll with distortion") {
  {  // the default scene at rest, then deformed, with the default sensor noise
    auto w = simtest::world();
    SimArm arm(simtest::context(SimArm::params(), {}, w.get()));
    w->start();
    cv::Mat img;
    w->render(img);
    check_against_reference(img, "render_rest.png");
    move(arm, *w, {2.0, 2.5}, 5);  // +40, +50 mm
    w->render(img);
    check_against_reference(img, "render_deformed.png");
  }
  {  // colour, a hidden marker
    auto w = simtest::world({{"camera.color", true}, {"camera.intensity_noise", 0.0}});
    SimArm arm(simtest::context(SimArm::params(), {}, w.get()));
    w->start();
    move(arm, *w, {-1.0, 2.0}, 5);
    w->hide_marker(1, 10);
    cv::Mat img;
    w->render(img);
    check_against_reference(img, "render_color.png");
  }
  {  // a rolled camera with lens distortion
    auto w = simtest::world({{"camera.roll_deg", 30.0},
                             {"camera.distortion", softservo::Doubles{-0.2, 0.05, 0, 0, 0}},
                             {"camera.intensity_noise", 0.0}});
    SimArm arm(simtest::context(SimArm::params(), {}, w.get()));
    w->start();
    move(arm, *w, {1.5, -1.0}, 5);
    cv::Mat img;
    w->render(img);
    check_against_reference(img, "render_roll_distorted.png");
  }
}

// Two worlds that differ only in how they render (same seed: same texture
// and noise), driven alike frame by frame: a velocity held for two cycles
// each frame, with a camera roll and a hidden marker from frame `event` on.
struct Twins {
  ElasticWorld a, b;
  SimArm arm_a, arm_b;
  Twins(const WorldConfig& ca, const WorldConfig& cb)
      : a(ca),
        b(cb),
        arm_a(simtest::context(SimArm::params(), {}, &a)),
        arm_b(simtest::context(SimArm::params(), {}, &b)) {
    a.start();
    b.start();
  }
  // Moves both, then renders both; returns how they differ.
  Difference frame(const Eigen::Vector2d& v, bool event, double roll, int hidden_marker) {
    if (event) {
      for (ElasticWorld* w : {&a, &b}) {
        if (roll != 0) w->set_camera_roll(roll);
        w->hide_marker(hidden_marker, 40);
      }
    }
    move(arm_a, a, v, 2);
    move(arm_b, b, v, 2);
    a.render(img_a);
    b.render(img_b);
    REQUIRE(img_a.size() == img_b.size());
    return difference(img_a, img_b);
  }
  cv::Mat img_a, img_b;
};

TEST_CASE("the cached layer of resting boxes gives the frames a whole redraw gives, through motion, rest and a roll") {
  WorldConfig plain_cfg;
  plain_cfg.render.cache = false;
  Twins t(WorldConfig{}, plain_cfg);  // cached, plain
  int layer_frames = 0;               // frames drawn while the gripper rested (in the layer)
  double worst = 0;
  for (int frame = 0; frame < 60; ++frame) {
    // moving (0-19), at rest (20-34: the gripper joins the layer), moving again (35-44), a roll and a hidden marker,
    // rest
    const bool moving = frame < 20 || (frame >= 35 && frame < 45);
    const Eigen::Vector2d v = moving ? Eigen::Vector2d(0.3 * std::sin(0.2 * frame), 0.25) : Eigen::Vector2d::Zero();
    const Difference d = t.frame(v, frame == 45, 20.0, 2);
    if (!moving) ++layer_frames;
    CAPTURE(frame);
    CHECK(d.differing_fraction <= 1e-4);  // exact, but for surfaces at exactly the same depth
    worst = std::max(worst, d.differing_fraction);
  }
  std::printf("cached vs whole redraw over 60 frames: worst differing fraction %.6f %%\n", 100 * worst);
  CHECK(layer_frames > 10);
}

TEST_CASE("two bands drawn at once give the same bits as one thread: grey with noise, colour, roll, distortion, rest") {
  struct Variant {
    const char* name;
    bool color;
    double roll;
    std::array<double, 5> distortion;
  };
  for (const Variant& v :
       {Variant{"grey, noise", false, 0.0, {0, 0, 0, 0, 0}}, Variant{"colour, noise", true, 0.0, {0, 0, 0, 0, 0}},
        Variant{"grey, roll 30, distortion", false, 30.0, {-0.2, 0.05, 0, 0, 0}}}) {
    CAPTURE(v.name);
    WorldConfig one, two;
    for (WorldConfig* c : {&one, &two}) {
      c->render.color = v.color;
      c->camera.roll_deg = v.roll;
      c->camera.distortion = v.distortion;
    }
    one.render.threads = 1;
    two.render.threads = 2;
    Twins t(one, two);
    for (int frame = 0; frame < 30; ++frame) {
      const bool moving = frame < 12 || frame >= 22;  // at rest in between: the gripper joins the cached layer
      const Eigen::Vector2d vel = moving ? Eigen::Vector2d(0.4 * std::sin(0.3 * frame), -0.3) : Eigen::Vector2d::Zero();
      const Difference d = t.frame(vel, frame == 25, 10.0, 1);  // then the camera rolled to 10° and a marker hidden
      CAPTURE(frame);
      CHECK(d.max_abs == 0);
    }
  }
}

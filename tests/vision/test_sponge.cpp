// The tracking checks on synthetic footage of a deforming sponge
// whose marker positions are known: accuracy over 300 frames, occlusion,
// a marker leaving the image. (The same checks on the simulator's own
// renders live in test_sim_footage.cpp.)
#include "lucas_kanade.hpp"
#include "markers.hpp"
#include "vision_support.hpp"

#include <doctest/doctest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <memory>

using namespace softservo;
using namespace vision_test;

namespace {

template <class T>
std::unique_ptr<Tracker> make(const std::map<std::string, Value>& over = {}) {
  return std::make_unique<T>(context_for(T::params(), over));
}

const Eigen::VectorXd kNoX = Eigen::VectorXd::Zero(0);

// Writes frame n with truth (green) and tracked points (red, or blue when
// invalid) for a look with an image viewer.
void picture(const std::string& name, const Frame& f, const std::vector<cv::Point2d>& truth, const PointSet& s) {
  cv::Mat img;
  if (f.image.channels() == 1)
    cv::cvtColor(f.image, img, cv::COLOR_GRAY2BGR);
  else
    img = f.image.clone();
  for (const auto& p : truth) cv::circle(img, p, 9, cv::Scalar(0, 200, 0), 1, cv::LINE_AA);
  for (int i = 0; i < s.size(); ++i) {
    const cv::Point2d p(s.uv[2 * i], s.uv[2 * i + 1]);
    const cv::Scalar c = s.valid[i] ? cv::Scalar(0, 0, 255) : cv::Scalar(255, 0, 0);
    cv::drawMarker(img, p, c, cv::MARKER_CROSS, 14, 1, cv::LINE_AA);
    cv::putText(img, std::to_string(i), p + cv::Point2d(6, -6), cv::FONT_HERSHEY_SIMPLEX, 0.45, c, 1, cv::LINE_AA);
  }
  cv::imwrite(std::string(SOFTSERVO_BINARY_DIR) + "/" + name, img);
}

struct Outcome {
  ErrorStats err;
  int invalid_while_visible = 0;
};

// Runs a tracker over the footage; errors over frames where the marker is
// drawn and the point valid.
Outcome run_clean(Tracker& tr, SyntheticSponge& sponge, const char* picture_name) {
  Outcome out;
  Frame f;
  std::vector<cv::Point2d> truth;
  std::vector<int> drawn;
  PointSet s;
  const TrackContext ctx{0.0, kNoX};
  for (int n = 0; n < sponge.options().frames; ++n) {
    sponge.render(n, f, truth, drawn);
    if (n == 0)
      tr.init(&f, ctx, s);
    else
      tr.track(&f, ctx, s);
    REQUIRE(s.size() == sponge.markers());
    for (int i = 0; i < s.size(); ++i) {
      if (!drawn[i]) continue;
      if (!s.valid[i]) {
        ++out.invalid_while_visible;
        continue;
      }
      out.err.add(std::hypot(s.uv[2 * i] - truth[i].x, s.uv[2 * i + 1] - truth[i].y));
    }
    if (n == 150 && picture_name) picture(picture_name, f, truth, s);
  }
  return out;
}

}  // namespace

TEST_CASE("lucas_kanade follows 5 markers for 300 frames: median <= 0.2 px, max <= 1 px") {
  for (bool bgr : {false, true}) {
    SpongeOptions o;
    o.bgr = bgr;
    SyntheticSponge sponge(o);
    auto tr = make<trackers::LucasKanadeTracker>({{"count", std::int64_t{5}}});
    const Outcome r = run_clean(*tr, sponge, bgr ? nullptr : "vision_lk_frame150.png");
    MESSAGE("lucas_kanade ", std::string(bgr ? "BGR" : "grey"), ": median ", r.err.median(), " px, max ", r.err.max(),
            " px over ", r.err.errors.size(), " point-frames");
    CHECK(r.invalid_while_visible == 0);
    CHECK(r.err.errors.size() == 5u * 300u);
    CHECK(r.err.median() <= 0.2);
    CHECK(r.err.max() <= 1.0);
  }
}

TEST_CASE("markers follows 5 markers for 300 frames: median <= 0.2 px, max <= 1 px") {
  SyntheticSponge sponge;
  auto tr = make<trackers::MarkerTracker>({{"count", std::int64_t{5}}});
  const Outcome r = run_clean(*tr, sponge, "vision_markers_frame150.png");
  MESSAGE("markers: median ", r.err.median(), " px, max ", r.err.max(), " px");
  CHECK(r.invalid_while_visible == 0);
  CHECK(r.err.errors.size() == 5u * 300u);
  CHECK(r.err.median() <= 0.2);
  CHECK(r.err.max() <= 1.0);
}

namespace {
// Occlusion of marker 2 for 10 frames from frame 100.
struct OcclusionRun {
  int first_invalid = -1;      // first frame (>= 100) where marker 2 is invalid
  int valid_while_hidden = 0;  // hidden frames where marker 2 still was valid
  int reacquired = -1;         // first frame >= 110 where marker 2 is valid again
  double err_after = 0;        // max error of marker 2 after re-acquisition
  int others_lost = 0;
};

OcclusionRun occlusion(Tracker& tr) {
  SpongeOptions o;
  o.occlude_marker = 2;
  o.occlude_from = 100;
  o.occlude_frames = 10;
  o.frames = 160;
  SyntheticSponge sponge(o);
  OcclusionRun r;
  Frame f;
  std::vector<cv::Point2d> truth;
  std::vector<int> drawn;
  PointSet s;
  const TrackContext ctx{0.0, kNoX};
  for (int n = 0; n < o.frames; ++n) {
    sponge.render(n, f, truth, drawn);
    if (n == 0)
      tr.init(&f, ctx, s);
    else
      tr.track(&f, ctx, s);
    for (int i = 0; i < 5; ++i)
      if (i != 2 && !s.valid[i]) ++r.others_lost;
    const bool hidden = n >= 100 && n < 110;
    if (hidden && !s.valid[2] && r.first_invalid < 0) r.first_invalid = n;
    if (hidden && s.valid[2]) ++r.valid_while_hidden;
    if (n >= 110 && s.valid[2]) {
      if (r.reacquired < 0) r.reacquired = n;
      r.err_after = std::max(r.err_after, std::hypot(s.uv[4] - truth[2].x, s.uv[5] - truth[2].y));
    }
    if (n == 105)
      picture(
          std::string("vision_occlusion_") + (dynamic_cast<trackers::MarkerTracker*>(&tr) ? "markers" : "lk") + ".png",
          f, truth, s);
  }
  return r;
}
}  // namespace

TEST_CASE("an occluded marker: lucas_kanade reports it invalid within 2 frames") {
  auto tr = make<trackers::LucasKanadeTracker>();
  const OcclusionRun r = occlusion(*tr);
  MESSAGE("LK: invalid from frame ", r.first_invalid, ", valid while hidden ", r.valid_while_hidden,
          " frames, re-seeded at ", r.reacquired, ", max error after ", r.err_after, " px");
  REQUIRE(r.first_invalid >= 100);
  CHECK(r.first_invalid <= 101);
  CHECK(r.valid_while_hidden <= 1);
  CHECK(r.others_lost == 0);
  // Re-seeding from the dot detector brings it back under its own index.
  CHECK(r.reacquired >= 110);
  CHECK(r.reacquired <= 112);
  CHECK(r.err_after <= 1.0);
}

TEST_CASE("LK alone follows the texture under a hidden marker: each occlusion check catches it by itself") {
  // Guards the test above against passing for another reason: with both
  // checks off LK stays "valid" on the bare texture; either check alone
  // (the dot under the point, the appearance) reports it.
  auto none = make<trackers::LucasKanadeTracker>(
      {{"min_similarity", -1.0}, {"reseed", false}, {"refine", std::string("none")}});
  const OcclusionRun a = occlusion(*none);
  auto dot_only = make<trackers::LucasKanadeTracker>({{"min_similarity", -1.0}, {"reseed", false}});
  const OcclusionRun b = occlusion(*dot_only);
  auto appearance_only = make<trackers::LucasKanadeTracker>({{"reseed", false}, {"refine", std::string("none")}});
  const OcclusionRun c = occlusion(*appearance_only);
  MESSAGE("valid while hidden (of 10 frames): no checks ", a.valid_while_hidden, ", dot check ", b.valid_while_hidden,
          ", appearance check ", c.valid_while_hidden);
  CHECK(a.valid_while_hidden >= 5);
  CHECK(b.valid_while_hidden <= 1);
  CHECK(c.valid_while_hidden <= 1);
}

TEST_CASE("an occluded marker: markers re-acquires it under its own index") {
  auto tr = make<trackers::MarkerTracker>();
  const OcclusionRun r = occlusion(*tr);
  MESSAGE("markers: invalid from frame ", r.first_invalid, ", re-acquired at ", r.reacquired, ", max error after ",
          r.err_after, " px");
  CHECK(r.first_invalid == 100);
  CHECK(r.valid_while_hidden == 0);
  CHECK(r.others_lost == 0);
  CHECK(r.reacquired == 110);
  CHECK(r.err_after <= 1.0);
}

TEST_CASE("a marker that leaves the image is reported invalid, never clamped") {
  for (int which = 0; which < 2; ++which) {
    SpongeOptions o;
    o.drift = 1.5;  // px/frame to the left: marker 0 (u ≈ 200) leaves after ~140 frames
    o.amplitude = 0;
    o.frames = 260;
    SyntheticSponge sponge(o);
    std::unique_ptr<Tracker> tr = which == 0 ? make<trackers::LucasKanadeTracker>() : make<trackers::MarkerTracker>();
    Frame f;
    std::vector<cv::Point2d> truth;
    std::vector<int> drawn;
    PointSet s;
    const TrackContext ctx{0.0, kNoX};
    int valid_outside = 0, invalid_frames = 0, last_valid = -1;
    double worst = 0;
    for (int n = 0; n < o.frames; ++n) {
      sponge.render(n, f, truth, drawn);
      if (n == 0)
        tr.get()->init(&f, ctx, s);
      else
        tr->track(&f, ctx, s);
      const bool outside = truth[0].x < -0.5;
      if (s.valid[0]) {
        last_valid = n;
        if (outside) ++valid_outside;
        // While valid it must be right: a point stuck at the border while the
        // marker moves on would show here.
        worst = std::max(worst, std::hypot(s.uv[0] - truth[0].x, s.uv[1] - truth[0].y));
      } else if (outside) {
        ++invalid_frames;
      }
    }
    MESSAGE(std::string(which == 0 ? "lucas_kanade" : "markers"), ": last valid frame ", last_valid,
            ", worst error while valid ", worst, " px");
    CHECK(valid_outside == 0);
    CHECK(invalid_frames > 0);
    CHECK(worst <= 1.0);
  }
}

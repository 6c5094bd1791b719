// The tracking checks on the simulator's own renders: the FEM
// sponge of sim.elastic, moved by its grasp, seen by its pinhole camera with
// noise_px = 0.2, compared against the world's exact marker projections.
#include "lucas_kanade.hpp"
#include "markers.hpp"
#include "vision_support.hpp"

#include "sim/world.hpp"

#include <doctest/doctest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <memory>
#include <numbers>

using namespace softservo;
using namespace vision_test;

namespace {

const Eigen::VectorXd kNoX = Eigen::VectorXd::Zero(0);

// 300 frames of the default world with the grasp moving on a smooth loop
// (a few cm and a few degrees: the sponge bends and stretches).
struct SimFootage {
  std::vector<cv::Mat> frames;
  std::vector<Eigen::VectorXd> uv;                 // exact projections
  std::vector<std::vector<std::uint8_t>> visible;  // projection valid (not hidden, inside)
};

SimFootage render_sim(int frames, int hide_marker = -1, int hide_from = 0, int hide_frames = 0, double slide = 0.0,
                      double cx_shift = 0.0) {
  softservo::sim::WorldConfig cfg;
  cfg.camera.noise_px = 0.2;
  cfg.camera.cx += cx_shift;  // moves the scene in the image (a camera looking further right)
  softservo::sim::ElasticWorld w(cfg, 3);
  w.start();
  SimFootage out;
  const int k = w.marker_count();
  const double two_pi = 2 * std::numbers::pi;
  for (int n = 0; n < frames; ++n) {
    const double tau = n / 300.0;
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translate(Eigen::Vector3d(0.012 * std::sin(two_pi * tau) - slide * n, 0.015 * std::sin(two_pi * tau * 1.5),
                                0.006 * std::sin(two_pi * tau * 2)));
    T.rotate(Eigen::AngleAxisd(0.15 * std::sin(two_pi * tau), Eigen::Vector3d::UnitZ()));
    w.body().set_grasp_motion(0, T);
    REQUIRE(w.advance(n / 30.0, 1 / 30.0).is_ok());
    // After advance(), which counts hidden cycles down: hidden in exactly
    // hide_frames renders.
    if (n == hide_from && hide_marker >= 0) w.hide_marker(hide_marker, hide_frames);
    cv::Mat img;
    w.render(img);
    Eigen::VectorXd uv(2 * k);
    std::vector<std::uint8_t> valid(static_cast<std::size_t>(k), 0);  // project_markers is [loop]: sized by us
    w.project_markers(uv, valid);
    out.frames.push_back(img);
    out.uv.push_back(uv);
    out.visible.push_back(valid);
  }
  return out;
}

struct Result {
  ErrorStats err;
  int invalid_while_visible = 0;
  std::vector<PointSet> s;
};

Result run(Tracker& tr, const SimFootage& f) {
  Result r;
  PointSet s;
  const TrackContext ctx{0.0, kNoX};
  for (std::size_t n = 0; n < f.frames.size(); ++n) {
    Frame fr{f.frames[n], n / 30.0, static_cast<std::int64_t>(n)};
    if (n == 0)
      tr.init(&fr, ctx, s);
    else
      tr.track(&fr, ctx, s);
    REQUIRE(s.size() == static_cast<int>(f.visible[n].size()));
    for (int i = 0; i < s.size(); ++i) {
      if (!f.visible[n][i]) continue;
      if (!s.valid[i]) {
        ++r.invalid_while_visible;
        continue;
      }
      r.err.add(std::hypot(s.uv[2 * i] - f.uv[n][2 * i], s.uv[2 * i + 1] - f.uv[n][2 * i + 1]));
    }
    r.s.push_back(s);
  }
  return r;
}

void picture(const std::string& name, const cv::Mat& frame, const Eigen::VectorXd& truth, const PointSet& s) {
  cv::Mat img;
  if (frame.channels() == 1)
    cv::cvtColor(frame, img, cv::COLOR_GRAY2BGR);
  else
    img = frame.clone();
  cv::resize(img, img, cv::Size(), 2, 2, cv::INTER_NEAREST);
  for (int i = 0; i < s.size(); ++i) {
    const cv::Point2d t(2 * truth[2 * i] + 0.5, 2 * truth[2 * i + 1] + 0.5);
    cv::circle(img, t, 14, cv::Scalar(0, 200, 0), 1, cv::LINE_AA);
    const cv::Point2d p(2 * s.uv[2 * i] + 0.5, 2 * s.uv[2 * i + 1] + 0.5);
    const cv::Scalar c = s.valid[i] ? cv::Scalar(0, 0, 255) : cv::Scalar(255, 0, 0);
    cv::drawMarker(img, p, c, cv::MARKER_CROSS, 20, 1, cv::LINE_AA);
    cv::putText(img, std::to_string(i), p + cv::Point2d(8, -8), cv::FONT_HERSHEY_SIMPLEX, 0.6, c, 1, cv::LINE_AA);
  }
  cv::imwrite(std::string(SOFTSERVO_BINARY_DIR) + "/" + name, img);
}

}  // namespace

TEST_CASE("sim footage: lucas_kanade and markers follow 5 markers for 300 frames, median <= 0.2 px, max <= 1 px") {
  const SimFootage f = render_sim(300);
  // The sim's markers lie along the top face's centre line: left to right.
  const std::map<std::string, Value> over = {{"count", std::int64_t{5}}, {"order", std::string("u")}};
  for (int which = 0; which < 2; ++which) {
    std::unique_ptr<Tracker> tr;
    if (which == 0)
      tr = std::make_unique<trackers::LucasKanadeTracker>(context_for(trackers::LucasKanadeTracker::params(), over));
    else
      tr = std::make_unique<trackers::MarkerTracker>(context_for(trackers::MarkerTracker::params(), over));
    const Result r = run(*tr, f);
    MESSAGE(std::string(which == 0 ? "sim, lucas_kanade" : "sim, markers"), ": median ", r.err.median(), " px, max ",
            r.err.max(), " px over ", r.err.errors.size(), " point-frames, invalid while visible ",
            r.invalid_while_visible);
    picture(which == 0 ? "vision_sim_lk_frame150.png" : "vision_sim_markers_frame150.png", f.frames[150], f.uv[150],
            r.s[150]);
    CHECK(r.invalid_while_visible == 0);
    CHECK(r.err.errors.size() == 5u * 300u);
    CHECK(r.err.median() <= 0.2);
    CHECK(r.err.max() <= 1.0);
  }
}

TEST_CASE("sim footage: a marker hidden by the simulator for 10 frames") {
  const SimFootage f = render_sim(160, 2, 100, 10);
  const std::map<std::string, Value> over = {{"count", std::int64_t{5}}, {"order", std::string("u")}};
  for (int which = 0; which < 2; ++which) {
    std::unique_ptr<Tracker> tr;
    if (which == 0)
      tr = std::make_unique<trackers::LucasKanadeTracker>(context_for(trackers::LucasKanadeTracker::params(), over));
    else
      tr = std::make_unique<trackers::MarkerTracker>(context_for(trackers::MarkerTracker::params(), over));
    const Result r = run(*tr, f);
    int first_hidden = -1, first_invalid = -1, back = -1, others_lost = 0;
    double err_after = 0;
    for (int n = 0; n < 160; ++n) {
      if (!f.visible[n][2] && first_hidden < 0) first_hidden = n;
      if (first_hidden >= 0 && !r.s[n].valid[2] && first_invalid < 0) first_invalid = n;
      if (first_invalid >= 0 && f.visible[n][2] && r.s[n].valid[2] && back < 0) back = n;
      if (back >= 0 && r.s[n].valid[2])
        err_after = std::max(err_after, std::hypot(r.s[n].uv[4] - f.uv[n][4], r.s[n].uv[5] - f.uv[n][5]));
      for (int i : {0, 1, 3, 4}) others_lost += !r.s[n].valid[i];
    }
    int hidden_frames = 0, last_hidden = -1;
    for (int n = 0; n < 160; ++n)
      if (!f.visible[n][2]) ++hidden_frames, last_hidden = n;
    MESSAGE(std::string(which == 0 ? "sim, lucas_kanade" : "sim, markers"), ": hidden frames ", first_hidden, "..",
            last_hidden, ", invalid from ", first_invalid, ", valid again at ", back, ", max error after ", err_after,
            " px");
    if (which == 0) picture("vision_sim_occlusion_lk.png", f.frames[105], f.uv[105], r.s[105]);
    REQUIRE(hidden_frames == 10);
    CHECK(first_invalid >= first_hidden);
    CHECK(first_invalid <= first_hidden + 1);  // within 2 frames
    CHECK(others_lost == 0);
    // Re-acquired under its own index (LK by re-seeding, markers by assignment).
    CHECK(back >= last_hidden + 1);
    CHECK(back <= last_hidden + 2);
    CHECK(err_after <= 1.0);
  }
}

TEST_CASE("sim footage: a marker that leaves the image is reported invalid, never clamped") {
  // The camera looks further right so the sponge's left end is at the image
  // edge; the grasp then pulls the left end out of the picture.
  const SimFootage f = render_sim(150, -1, 0, 0, 0.0003, -235.0);
  const std::map<std::string, Value> over = {{"order", std::string("u")}};
  for (int which = 0; which < 2; ++which) {
    std::unique_ptr<Tracker> tr;
    if (which == 0)
      tr = std::make_unique<trackers::LucasKanadeTracker>(context_for(trackers::LucasKanadeTracker::params(), over));
    else
      tr = std::make_unique<trackers::MarkerTracker>(context_for(trackers::MarkerTracker::params(), over));
    PointSet s;
    const TrackContext ctx{0.0, kNoX};
    int outside = 0, valid_outside = 0;
    double worst = 0;
    for (int n = 0; n < 150; ++n) {
      Frame fr{f.frames[n], n / 30.0, n};
      if (n == 0)
        tr->init(&fr, ctx, s);
      else
        tr->track(&fr, ctx, s);
      if (n == 0) REQUIRE(s.size() == 5);
      if (!f.visible[n][0]) ++outside;
      if (s.valid[0]) {
        if (!f.visible[n][0])
          ++valid_outside;
        else
          worst = std::max(worst, std::hypot(s.uv[0] - f.uv[n][0], s.uv[1] - f.uv[n][1]));
      }
      if (n == 149 && which == 0) picture("vision_sim_leaving_lk.png", f.frames[n], f.uv[n], s);
    }
    MESSAGE(std::string(which == 0 ? "sim, lucas_kanade" : "sim, markers"), ": marker 0 outside in ", outside,
            " frames, valid there in ", valid_outside, ", worst error while valid ", worst, " px");
    REQUIRE(outside > 10);  // the scenario really takes it out
    CHECK(valid_outside == 0);
    CHECK(worst <= 1.0);
  }
}

#include "bench_contour.hpp"

#include "contour.hpp"
#include "sim/world.hpp"

#include "softservo/camera.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <vector>

using namespace softservo;
using clk = std::chrono::steady_clock;

namespace {

// 100 frames of the sponge squeezed and released by its two grippers, or
// of the beam bent into an S and back (colour: a yellow object on a blue
// cloth, grey grippers), rendered once: the renderer's time is not counted.
std::vector<cv::Mat> footage(bool beam, int frames) {
  softservo::sim::WorldConfig w;
  auto& b = w.body;
  b.markers.clear();
  if (beam) {
    b.size = {0.30, 0.03, 0.03};
    b.origin = {0.30, -0.015, 0.20};
    b.cells = {10, 1, 1};
    b.element = softservo::sim::ElementType::Tet10;
    b.clamped = softservo::sim::Face::XMinus;
    b.grasps = {softservo::sim::Face::XPlus};
    b.grasp_depth = 0.015;
    w.camera.position = {0.45, -0.55, 0.50};
    w.camera.look_at = {0.45, 0.0, 0.20};
  } else {
    b.clamped.reset();
    b.grasps = {softservo::sim::Face::XMinus, softservo::sim::Face::XPlus};
  }
  w.render.color = true;
  w.render.backdrop = softservo::sim::Backdrop::Plain;
  w.render.threads = 1;
  softservo::sim::ElasticWorld world(w, 1);
  world.start();
  std::vector<cv::Mat> out;
  for (int n = 0; n < frames; ++n) {
    const double a = 0.5 - 0.5 * std::cos(2 * M_PI * n / frames);
    for (int g = 0; g < world.body().grasp_count(); ++g) {
      Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
      if (beam)
        T.translate(Eigen::Vector3d(-0.02 * a, 0, 0.05 * a));
      else
        T.translate(Eigen::Vector3d((g == 0 ? 0.008 : -0.008) * a, 0, 0));
      world.body().set_grasp_motion(g, T);
    }
    world.body().solve();
    cv::Mat img;
    world.render(img);
    out.push_back(img);
  }
  return out;
}

double per_frame_us(Tracker& tr, const std::vector<cv::Mat>& imgs) {
  PointSet s;
  const Eigen::VectorXd x = Eigen::VectorXd::Zero(0);
  const TrackContext ctx{0.0, x};
  Frame f{imgs[0], 0.0, 0};
  tr.init(&f, ctx, s);
  const auto t0 = clk::now();
  for (std::size_t n = 1; n < imgs.size(); ++n) {
    Frame g{imgs[n], n / 30.0, static_cast<std::int64_t>(n)};
    tr.track(&g, ctx, s);
  }
  return std::chrono::duration<double, std::micro>(clk::now() - t0).count() / static_cast<double>(imgs.size() - 1);
}

}  // namespace

void print_contour_costs(double lk_default_us) {
  const int frames = 100, reps = 3;
  const std::vector<cv::Mat> sponge = footage(false, frames), beam = footage(true, frames);
  std::printf(
      "\ncontour tracker cost per frame, 640x480 colour (rendered sponge / beam, grippers in view), %d frames "
      "(best of %d), us\n",
      frames, reps);
  std::printf("%-34s %6s %10s %14s\n", "configuration", "N", "us/frame", "/ lucas_kanade");
  struct Row {
    const char* what;
    bool beam;
    int count;
    std::map<std::string, Value> over;
  };
  const std::map<std::string, Value> colour{
      {"channel", std::string("yellow_blue")}, {"segment", std::string("threshold")}, {"threshold", std::int64_t{150}}};
  const auto with = [&](std::map<std::string, Value> extra) {
    auto m = colour;
    for (auto& [k, v] : extra) m[k] = v;
    return m;
  };
  const std::vector<Row> rows{
      {"sponge, closed", false, 16, colour},
      {"sponge, closed", false, 64, colour},
      {"sponge, closed", false, 200, colour},
      {"sponge, closed, occlusion = bridge", false, 64, with({{"occlusion", std::string("bridge")}})},
      {"sponge, closed, smooth = 0", false, 64, with({{"smooth", 0.0}})},
      {"beam, open (centre line)", true, 24, with({{"outline", std::string("open")}})},
      {"beam, open, iterations = 1", true, 24,
       with({{"outline", std::string("open")}, {"iterations", std::int64_t{1}}})},
  };
  for (const auto& row : rows) {
    double best = 1e300;
    for (int r = 0; r < reps; ++r) {
      Context ctx;
      for (const auto& s : trackers::ContourTracker::params())
        if (s.default_value()) ctx.params.set(s.name(), *s.default_value());
      for (const auto& [k, v] : row.over) ctx.params.set(k, v);
      ctx.params.set("count", std::int64_t{row.count});
      trackers::ContourTracker tr(ctx);
      best = std::min(best, per_frame_us(tr, row.beam ? beam : sponge));
    }
    std::printf("%-34s %6d %10.1f %14.2f\n", row.what, row.count, best, best / lk_default_us);
  }
  std::printf(
      "/ lucas_kanade = against lucas_kanade's default configuration at k = 20 points (the table above). The\n"
      "contour tracker's work is per frame, not per point: threshold, closing and contour search of the whole image,\n"
      "then the object's window (fill, opening, blur, iso-line); N only changes the sampling.\n");
}

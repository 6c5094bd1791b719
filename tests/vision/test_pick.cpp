// Click-to-pick initial points (`softservo run --pick`), driven by a
// scripted window instead of a person: the picking rules, and the whole path
// through the host — first frame of sim.camera, clicks a few pixels off the
// dots, the pipeline rebuilt with `tracker.initial_points`, and the vision task
// converging from those points.
#include "../faults/run_support.hpp"
#include "cli/pick_initial_points.hpp"

#include <doctest/doctest.h>

#include <deque>
#include <filesystem>

using namespace softservo;
using host::PickEvent;
using softservo::testing::read_text;

namespace {

// Plays back a fixed list of events; when it runs out it cancels, so a
// picking loop that never finishes fails instead of hanging.
class ScriptedWindow final : public host::PickWindow {
 public:
  explicit ScriptedWindow(std::deque<PickEvent> events) : events_(std::move(events)) {}
  void show(const cv::Mat& image) override {
    last_shown = image.clone();
    ++shown;
  }
  PickEvent next_event() override {
    if (events_.empty()) return {PickEvent::Kind::Cancel, {}};
    const PickEvent e = events_.front();
    events_.pop_front();
    return e;
  }
  cv::Mat last_shown;
  int shown = 0;

 private:
  std::deque<PickEvent> events_;
};

PickEvent click(double u, double v) { return {PickEvent::Kind::Click, {u, v}}; }
PickEvent key(PickEvent::Kind k) { return {k, {}}; }

}  // namespace

TEST_CASE("PointPicker places points in click order, undoes the last one and ignores clicks outside") {
  host::PointPicker picker(2);
  const cv::Size image(640, 480);
  picker.click({10, 20}, image);
  picker.click({-1, 20}, image);   // outside
  picker.click({10, 480}, image);  // outside (rows 0..479)
  REQUIRE(picker.points().size() == 1);
  picker.undo();
  CHECK(picker.points().empty());
  picker.undo();  // nothing to undo: harmless
  picker.click({100.5, 200.25}, image);
  picker.click({300, 400}, image);
  CHECK(picker.complete());
  picker.click({50, 50}, image);  // once complete, ignored
  REQUIRE(picker.points().size() == 2);
  CHECK(picker.points()[0] == cv::Point2d(100.5, 200.25));
  CHECK(picker.points()[1] == cv::Point2d(300, 400));
  CHECK(picker.instruction().find("Enter") != std::string::npos);
}

TEST_CASE("pick_points accepts only when every point is placed; cancelling gives nothing") {
  const cv::Mat frame(120, 160, CV_8UC1, cv::Scalar(128));
  SUBCASE("accept") {
    ScriptedWindow w({click(10, 10), key(PickEvent::Kind::Accept), key(PickEvent::Kind::None), click(20, 20),
                      key(PickEvent::Kind::Undo), click(30, 40), key(PickEvent::Kind::Accept)});
    const auto pts = host::pick_points(frame, 2, w);
    REQUIRE(pts);
    REQUIRE(pts->size() == 2);
    CHECK((*pts)[0] == cv::Point2d(10, 10));
    CHECK((*pts)[1] == cv::Point2d(30, 40));
    // The last image shown is the frame with both points drawn (green) in colour.
    REQUIRE(w.last_shown.type() == CV_8UC3);
    CHECK(w.last_shown.at<cv::Vec3b>(40, 30)[1] > 150);
    CHECK(w.last_shown.at<cv::Vec3b>(100, 100) == cv::Vec3b(128, 128, 128));
  }
  SUBCASE("cancel") {
    ScriptedWindow w({click(10, 10), key(PickEvent::Kind::Cancel)});
    CHECK_FALSE(host::pick_points(frame, 2, w));
  }
  SUBCASE("the override names the tracker's initial points") {
    CHECK(host::initial_points_override({{1, 2}, {3.456, 4}}) == "tracker.initial_points=[[1.00, 2.00], [3.46, 4.00]]");
  }
}

TEST_CASE("--pick: clicked points become the tracker's initial points and the vision task converges") {
  const std::string config = std::string(SOFTSERVO_SOURCE_DIR) + "/configs/sim_point_2dof_vision.toml";
  const auto reg = softservo::testing::registry();
  const host::Registry& registry = *reg;

  // Where the dots are in the first frame: what the tracker finds by itself.
  std::vector<cv::Point2d> dots;
  {
    const auto cfg = host::ConfigDocument::load(config, {}).resolve(registry);
    auto p = host::Pipeline::build(cfg, registry);
    p.camera->start();
    p.world->start();
    Frame f;
    REQUIRE(p.camera->grab(0.0, f));
    PointSet s;
    p.tracker->init(&f, TrackContext{0.0, Eigen::VectorXd::Zero(2)}, s);
    REQUIRE(s.size() == 5);
    for (int i = 0; i < s.size(); ++i) dots.emplace_back(s.uv(2 * i), s.uv(2 * i + 1));
  }

  // A person's clicks: about 2 px off each dot, one mistake undone.
  std::deque<PickEvent> script{click(dots[0].x + 1.5, dots[0].y - 1.5), click(300, 300), key(PickEvent::Kind::Undo)};
  for (std::size_t i = 1; i < dots.size(); ++i) script.push_back(click(dots[i].x - 1.6, dots[i].y + 1.2));
  script.push_back(key(PickEvent::Kind::Accept));
  ScriptedWindow window(script);

  // As `run --pick` does it: pick on one pipeline, then replace it by one
  // built with the override (replacing must free the robots before the
  // world they use: the sanitizer build checks that).
  auto cfg = host::ConfigDocument::load(config, {}).resolve(registry);
  auto p = host::Pipeline::build(cfg, registry);
  CHECK(host::points_to_pick(p) == 5);
  const auto picked = host::pick_initial_points(cfg, p, window);
  REQUIRE(picked);
  const std::string override_text = *picked;
  INFO(override_text);
  CHECK(override_text.rfind("tracker.initial_points=[[", 0) == 0);

  // The rebuilt pipeline: the tracker starts on the dots (its refinement
  // snaps the sloppy clicks to their centroids), and the task converges.
  cfg = host::ConfigDocument::load(config, {override_text}).resolve(registry);
  p = host::Pipeline::build(cfg, registry);
  host::RunOptions opt;
  opt.out_dir = std::string(SOFTSERVO_BINARY_DIR) + "/test-runs/vision-pick";
  std::filesystem::remove_all(opt.out_dir);
  opt.quiet = true;
  struct FirstPoints final : Observer {
    std::vector<cv::Point2d> pts;
    void on_start(const ObserverView& v) override {
      for (int i = 0; i < v.points.size(); ++i) pts.emplace_back(v.points.uv(2 * i), v.points.uv(2 * i + 1));
    }
    void on_cycle(const ObserverView&) override {}
  };
  auto first = std::make_shared<FirstPoints>();
  p.observers.push_back(host::ObserverSlot{"observers[0]", "test", first});
  const auto result = host::run_pipeline(p, cfg, opt);
  CHECK(result.converged);
  REQUIRE(first->pts.size() == dots.size());
  for (std::size_t i = 0; i < dots.size(); ++i) CHECK(cv::norm(first->pts[i] - dots[i]) < 0.3);
  CHECK(read_text(opt.out_dir + "/config.toml").find("initial_points") != std::string::npos);
}

TEST_CASE("--pick refuses a pipeline without a camera, and a tracker that takes no initial points") {
  const auto reg = softservo::testing::registry();
  const host::Registry& registry = *reg;
  ScriptedWindow window({});
  auto refusal = [&](const std::string& file) {
    const auto cfg =
        host::ConfigDocument::load(std::string(SOFTSERVO_SOURCE_DIR) + "/configs/" + file, {}).resolve(registry);
    auto p = host::Pipeline::build(cfg, registry);
    try {
      host::pick_initial_points(cfg, p, window);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  CHECK(refusal("linear_point_2dof.toml").find("needs a [camera]") != std::string::npos);
  CHECK(refusal("sim_point_2dof.toml").find("sim.truth takes no `initial_points`") != std::string::npos);
  CHECK(window.shown == 0);
}

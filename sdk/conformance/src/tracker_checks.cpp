// Tracker checks on synthetic textured images with exact ground truth:
// sub-pixel accuracy under translation and rotation, and a point that leaves
// the image reported invalid (never clamped to the border or guessed).
// Trackers of outlines (trait "outline": their points slide along the
// object's edge, they are not fixed on it) get a bright shape on a plain
// backdrop instead, and each valid point is measured against the nearest
// point of the true outline.
#include "kit.hpp"
#include "synthetic_images.hpp"

#include "softservo/conformance/allocation_counter.hpp"

#include <cmath>

namespace softservo::conformance::detail {

namespace {

constexpr int kW = 320, kH = 240;
constexpr double kMaxError = 1.0;  // px: sub-pixel means every valid point within 1 px
constexpr double kRmsError = 0.5;  // px

const std::vector<cv::Point2d>& kDots = tracker_dots();

struct Motion {
  cv::Point2d t;
  double angle;
};

struct TrackRun {
  std::string failure;  // init or match problem, empty if it ran
  double max_error = 0.0, rms = 0.0;
  int samples = 0, invalid_inside = 0, valid_outside = 0, outside = 0;
  double worst_outside_error = 0.0;  // distance of a point wrongly kept valid outside the image
};

// default_params() already gives `initial` / `count` the scene's dots.
Params tracker_params(const ComponentInfo& info, const Options& opt) { return configured_params(info, 0, opt); }

// Where a tracked point's truth is in one frame: not judged (near the
// image's border, or matched to no dot), outside the image, or inside it,
// with the point's error against it.
struct Truth {
  enum Where { Ignored, Outside, Inside } where;
  double error;
};

// One run of a tracker over a synthetic scene, the part both scenes share:
// constructs the tracker, inits it on motions[0]'s frame, asks `accept`
// whether the init's points can be judged (a failure, or empty), then tracks
// every later frame and tallies `judge`'s truth of every point of frames
// first_judged and on. render(motion, image) draws a frame; judge(k, i, s)
// is point i's truth in frame k.
template <class Render, class Accept, class Judge>
TrackRun run_scene(const ComponentInfo& info, const Options& opt, const std::vector<Motion>& motions,
                   std::size_t first_judged, const Render& render, const Accept& accept, const Judge& judge) {
  TrackRun out;
  std::string error;
  auto tracker = make_as<Tracker>(info, make_context(info, tracker_params(info, opt), 0, 0, opt.seed), error);
  if (!tracker) {
    out.failure = "does not construct: " + error;
    return out;
  }
  Frame frame;
  render(motions.front(), frame.image);
  frame.t = 0.0;
  frame.index = 0;
  const Vector no_x;
  PointSet s;
  try {
    tracker->init(&frame, TrackContext{0.0, no_x}, s);
  } catch (const std::exception& e) {
    out.failure = std::string("init failed: ") + e.what();
    return out;
  }
  out.failure = accept(s);
  if (!out.failure.empty()) return out;
  double sum2 = 0.0;
  for (std::size_t k = 0; k < motions.size(); ++k) {
    if (k > 0) {
      render(motions[k], frame.image);
      frame.t = static_cast<double>(k) * 0.04;
      frame.index = static_cast<std::int64_t>(k);
      tracker->track(&frame, TrackContext{frame.t, no_x}, s);
    }
    if (k < first_judged) continue;
    for (int i = 0; i < s.size(); ++i) {
      const Truth truth = judge(k, i, s);
      const bool valid = s.valid[static_cast<std::size_t>(i)] != 0;
      if (truth.where == Truth::Ignored) continue;
      if (truth.where == Truth::Outside) {
        ++out.outside;
        if (valid) {
          ++out.valid_outside;
          out.worst_outside_error = std::max(out.worst_outside_error, truth.error);
        }
        continue;
      }
      if (!valid) {
        ++out.invalid_inside;
        continue;
      }
      out.max_error = std::max(out.max_error, truth.error);
      sum2 += truth.error * truth.error;
      ++out.samples;
    }
  }
  out.rms = out.samples ? std::sqrt(sum2 / out.samples) : 0.0;
  return out;
}

// A point tracker on the textured scene: each point is the dot nearest it
// at init (3 or more must be within 2 px of one), judged in every later
// frame against that dot; a dot near the image's border is not judged.
TrackRun run_sequence(const ComponentInfo& info, const Options& opt, const std::vector<Motion>& motions) {
  const TexturedScene scene(kW, kH, kDots);
  std::vector<int> dot_of;  // which dot each tracked point is, or -1
  const auto render = [&](const Motion& m, cv::Mat& image) { scene.render(m.t, m.angle, image); };
  const auto accept = [&](const PointSet& s) -> std::string {
    dot_of.assign(static_cast<std::size_t>(s.size()), -1);
    int matched = 0;
    for (int i = 0; i < s.size(); ++i) {
      double best = 1e9;
      for (std::size_t j = 0; j < kDots.size(); ++j) {
        const cv::Point2d q = scene.dot(j, motions.front().t, motions.front().angle);
        const double dist = std::hypot(s.uv(2 * i) - q.x, s.uv(2 * i + 1) - q.y);
        if (dist < best) {
          best = dist;
          dot_of[static_cast<std::size_t>(i)] = static_cast<int>(j);
        }
      }
      if (best <= 2.0 * kMaxError)
        ++matched;
      else
        dot_of[static_cast<std::size_t>(i)] = -1;
    }
    if (matched >= 3) return {};
    return fmt::format("init gave {} points, {} of them within {} px of a dot", s.size(), matched, num(2 * kMaxError));
  };
  const auto judge = [&](std::size_t k, int i, const PointSet& s) -> Truth {
    const int j = dot_of[static_cast<std::size_t>(i)];
    if (j < 0) return {Truth::Ignored, 0.0};
    const cv::Point2d q = scene.dot(static_cast<std::size_t>(j), motions[k].t, motions[k].angle);
    const bool outside = q.x < -3 || q.y < -3 || q.x > kW + 2 || q.y > kH + 2;
    const bool inside = q.x > 12 && q.y > 12 && q.x < kW - 13 && q.y < kH - 13;
    const double err = std::hypot(s.uv(2 * i) - q.x, s.uv(2 * i + 1) - q.y);
    if (outside) return {Truth::Outside, err};
    return {inside ? Truth::Inside : Truth::Ignored, err};  // partly visible near the border: either answer is fine
  };
  return run_scene(info, opt, motions, 1, render, accept, judge);
}

// An outline tracker on the silhouette scene: every valid point against
// the true outline, from the first frame on; a valid point whose nearest
// outline point is outside the image (it runs along the image's edge,
// where the object is cut) counts as "valid outside".
TrackRun run_outline_sequence(const ComponentInfo& info, const Options& opt, const std::vector<Motion>& motions) {
  const SilhouetteScene scene(kW, kH);
  const auto render = [&](const Motion& m, cv::Mat& image) { scene.render(m.t, m.angle, image); };
  const auto accept = [](const PointSet& s) -> std::string {
    if (s.size() >= 3) return {};
    return fmt::format("init gave {} points; an outline needs 3 or more", s.size());
  };
  const auto judge = [&](std::size_t k, int i, const PointSet& s) -> Truth {
    bool inside = true;
    const cv::Point2d p(s.uv(2 * i), s.uv(2 * i + 1));
    const double err = scene.distance(p, motions[k].t, motions[k].angle, &inside);
    // Not on the visible outline: on the image's edge.
    return {!inside || err > 3.0 ? Truth::Outside : Truth::Inside, err};
  };
  return run_scene(info, opt, motions, 0, render, accept, judge);
}

TrackRun run_any(const ComponentInfo& info, const Options& opt, const std::vector<Motion>& motions) {
  return has_trait(info, "outline") ? run_outline_sequence(info, opt, motions) : run_sequence(info, opt, motions);
}

void report_accuracy(Reporter& r, const std::string& check, const std::string& what, const TrackRun& run) {
  const std::string expected =
      fmt::format("every point inside stays valid, max error ≤ {} px, RMS ≤ {} px", num(kMaxError), num(kRmsError));
  if (!run.failure.empty()) {
    r.fail(check, what + ": " + run.failure, expected);
    return;
  }
  const bool ok = run.samples > 0 && run.max_error <= kMaxError && run.rms <= kRmsError && run.invalid_inside == 0;
  r.verdict(ok, check,
            fmt::format("{}: max error {} px, RMS {} px over {} point-frames, {} lost while inside", what,
                        num(run.max_error), num(run.rms), run.samples, run.invalid_inside),
            expected);
}

const char* const kReadsX = "not applicable: the tracker computes s from x, not from images (trait reads-x)";

std::vector<Motion> translation() {
  std::vector<Motion> out;
  for (int k = 0; k <= 40; ++k) out.push_back({{0.37 * k, 0.23 * k}, 0.0});
  return out;
}

void check_translation(const ComponentInfo& info, const Shape&, const Options& opt, Reporter& r) {
  if (has_trait(info, "reads-x")) return r.skip("translation", kReadsX);
  report_accuracy(r, "translation", "0.37, 0.23 px/frame for 40 frames", run_any(info, opt, translation()));
}

void check_rotation(const ComponentInfo& info, const Shape&, const Options& opt, Reporter& r) {
  if (has_trait(info, "reads-x")) return r.skip("rotation", kReadsX);
  std::vector<Motion> rotation;
  for (int k = 0; k <= 40; ++k) rotation.push_back({{0.0, 0.0}, k * 0.4 * M_PI / 180.0});
  report_accuracy(r, "rotation", "0.4°/frame about the centre for 40 frames", run_any(info, opt, rotation));
}

void check_leaves_image(const ComponentInfo& info, const Shape&, const Options& opt, Reporter& r) {
  if (has_trait(info, "reads-x")) return r.skip("leaves-image", kReadsX);
  std::vector<Motion> exit_right;
  for (int k = 0; k <= 40; ++k) exit_right.push_back({{3.0 * k, 0.0}, 0.0});
  const TrackRun run = run_any(info, opt, exit_right);
  const std::string expected = "a point whose true position is outside the image is invalid";
  if (!run.failure.empty())
    r.fail("leaves-image", run.failure, expected);
  else if (run.outside == 0)
    r.fail("leaves-image", "no point left the image (kit error)", expected);
  else
    r.verdict(run.valid_outside == 0, "leaves-image",
              fmt::format("pattern moved 3 px/frame to the right: {} of {} point-frames outside the image reported "
                          "valid{}",
                          run.valid_outside, run.outside,
                          run.valid_outside ? " (up to " + num(run.worst_outside_error) + " px off)" : ""),
              expected);
}

void check_tracker_heap_steady(const ComponentInfo& info, const Shape&, const Options& opt, Reporter& r) {
  if (!allocation_counter_ready(r, "heap-steady")) return;
  std::string error;
  auto tracker = make_as<Tracker>(info, make_context(info, tracker_params(info, opt), 0, 0, opt.seed), error);
  if (!tracker) return r.fail("heap-steady", "does not construct any more: " + error, "constructs");
  const bool images = !has_trait(info, "reads-x");
  const bool outline = has_trait(info, "outline");
  const TexturedScene scene(kW, kH, kDots);
  const SilhouetteScene shape(kW, kH);
  const auto render = [&](const Motion& m, cv::Mat& img) {
    if (outline)
      shape.render(m.t, m.angle, img);
    else
      scene.render(m.t, m.angle, img);
  };
  const auto motions = translation();
  Frame frame;
  render(motions.front(), frame.image);
  // A tracker that reads x wants as many coordinates as its mapping has:
  // the first size its init accepts.
  Vector x = Vector::Zero(2);
  PointSet s;
  for (int m = 1; !images && m <= 8; ++m) {
    try {
      x = Vector::Zero(m);
      tracker->init(nullptr, TrackContext{0.0, x}, s);
      break;
    } catch (const std::exception&) {
      if (m == 8) throw;
    }
  }
  if (images) tracker->init(&frame, TrackContext{0.0, x}, s);
  Vector log_buffer(static_cast<Eigen::Index>(tracker->log_columns().size()));
  AllocationCount half[2];  // the first and the second half of the calls
  int calls = 0;
  for (std::size_t k = 1; k < motions.size(); ++k) {
    render(motions[k], frame.image);  // not counted: the camera's work
    frame.t = k * 0.04;
    frame.index = static_cast<std::int64_t>(k);
    const TrackContext ctx{frame.t, x};
    if (k == 1) {  // warm-up
      tracker->track(images ? &frame : nullptr, ctx, s);
      tracker->log_values(log_buffer);
      continue;
    }
    const AllocationCount n = count_allocations([&] {
      tracker->track(images ? &frame : nullptr, ctx, s);
      tracker->log_values(log_buffer);
    });
    AllocationCount& h = half[2 * k >= motions.size() ? 1 : 0];
    h.allocations += n.allocations;
    h.frees += n.frees;
    h.bytes += n.bytes;
    h.net_bytes += n.net_bytes;
    ++calls;
  }
  report_acquisition_heap(r, "heap-steady", fmt::format("{} track and log_values calls (a translating scene)", calls),
                          half[0], half[1]);
}

}  // namespace

std::vector<Check> tracker_checks() {
  return {
      {"translation", "points follow a translating textured scene within 1 px (RMS 0.5 px)", check_translation},
      {"rotation", "points follow a rotating textured scene within 1 px (RMS 0.5 px)", check_rotation},
      {"leaves-image", "a point that leaves the image is reported invalid, never clamped or guessed",
       check_leaves_image},
      {"heap-steady",
       "track and log_values return every heap byte they take once running ([acquire]: malloc level, no net growth)",
       check_tracker_heap_steady},
  };
}

}  // namespace softservo::conformance::detail

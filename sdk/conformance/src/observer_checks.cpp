// Observer checks (softservo/observer.hpp): a whole run of synthetic views
// without a frame (start, every run state, finish with a stop reason), views
// with a frame and an overlay for an observer that asks for them, and no
// heap call in on_cycle on the steady path.
#include "kit.hpp"

#include "softservo/conformance/allocation_counter.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <vector>

namespace softservo::conformance::detail {

namespace {

constexpr int kPoints = 4;

// The signals of a synthetic run: Δη decaying from 10 px, Â fixed, u = −Δη.
// Overwritten in place every cycle, as the host does.
struct SyntheticRun {
  int m;
  Vector eta, error, target, u, x, p;
  Matrix jacobian;
  PointSet points{kPoints};
  Frame frame;
  cv::Mat overlay;
  explicit SyntheticRun(int m_)
      : m(m_),
        eta(Vector::Zero(m_)),
        error(Vector::Zero(m_)),
        target(Vector::Constant(m_, 100.0)),
        u(Vector::Zero(m_)),
        x(Vector::Zero(m_)),
        p(Vector::Zero(m_)),
        jacobian(Matrix::Identity(m_, m_)) {
    frame.image = cv::Mat(480, 640, CV_8UC3, cv::Scalar(200, 200, 200));
    overlay = frame.image.clone();
    cv::circle(overlay, {320, 240}, 8, cv::Scalar(0, 255, 0), 2);
  }
  void step(long n) {
    const double t = n * kDt;
    for (int i = 0; i < m; ++i) error(i) = 10.0 * std::exp(-t) * (i % 2 ? -1.0 : 1.0);
    eta = target + error;
    u = -error;
    x += u * kDt;
    for (int j = 0; j < kPoints; ++j) {
      points.uv(2 * j) = 100.0 + 40.0 * j + error(0);
      points.uv(2 * j + 1) = 200.0 + error(m > 1 ? 1 : 0);
      points.valid[j] = j == 3 && n % 50 < 5 ? 0 : 1;  // a point lost now and then
    }
    frame.t = t;
    frame.index = n / 8;  // a 30 fps camera under a 250 Hz loop, roughly
  }
  ObserverView view(long n, RunState state, const char* reason, bool with_images) const {
    return ObserverView{n * kDt,
                        n,
                        state,
                        reason,
                        eta,
                        error,
                        target,
                        u,
                        x,
                        jacobian,
                        p,
                        0.5 * error.squaredNorm(),
                        points,
                        with_images ? &frame : nullptr,
                        with_images && n % 8 == 0 ? &overlay : nullptr};
  }
};

RunState state_at(long n, long cycles) {
  if (n < cycles / 4) return RunState::Initialising;
  if (n < 3 * cycles / 4) return RunState::Controlling;
  return RunState::Holding;
}

// `clock`: a virtual-time run lets an observer wait for its own work (a
// writer's full buffer), a wall-clock run does not (softservo::Clock).
std::unique_ptr<Observer> make_observer(const ComponentInfo& info, const Shape& shape, const Options& opt,
                                        softservo::Clock clock = softservo::Clock::Virtual) {
  std::string error;
  Context ctx = make_context(info, configured_params(info, shape.task_dim, opt), shape.task_dim, 0, opt.seed);
  ctx.clock = clock;
  auto o = make_as<Observer>(info, ctx, error);
  if (!o) throw Error("does not construct any more: " + error);
  return o;
}

int task_dim(const Shape& shape) { return shape.task_dim > 0 ? shape.task_dim : 2; }

// A whole run: on_start, `cycles` on_cycle through every state, on_finish.
void run_through(Observer& o, SyntheticRun& run, long cycles, bool with_images, const char* reason) {
  run.step(0);
  o.on_start(run.view(-1, RunState::Initialising, "", with_images));
  for (long n = 0; n < cycles; ++n) {
    run.step(n);
    o.on_cycle(run.view(n, state_at(n, cycles), "", with_images));
  }
  run.u.setZero();
  o.on_finish(run.view(cycles - 1, RunState::Stopped, reason, with_images));
}

void check_run(const ComponentInfo& info, const Shape& shape, const Options& opt, Reporter& r) {
  constexpr long kCycles = 500;
  for (const char* reason : {"converged", "fault: stale state"}) {
    auto o = make_observer(info, shape, opt);
    SyntheticRun run(task_dim(shape));
    run_through(*o, run, kCycles, false, reason);
  }
  r.pass("run",
         fmt::format("on_start, {} on_cycle (initialising, controlling, holding, a point lost now and then), "
                     "on_finish (converged; fault) at m = {}, without frame or overlay, twice",
                     kCycles, task_dim(shape)),
         "no exception, no crash, even with frame = overlay = null");
}

void check_images(const ComponentInfo& info, const Shape& shape, const Options& opt, Reporter& r) {
  auto o = make_observer(info, shape, opt);
  if (!o->wants_frame() && !o->wants_overlay()) {
    r.skip("images", "not applicable: wants neither the frame nor the overlay");
    return;
  }
  constexpr long kCycles = 200;
  SyntheticRun run(task_dim(shape));
  run_through(*o, run, kCycles, true, "timeout");
  r.pass("images", fmt::format("{} cycles with a 640×480 BGR frame and an overlay every 8th cycle", kCycles),
         "no exception, no crash");
}

void check_observer_no_alloc(const ComponentInfo& info, const Shape& shape, const Options& opt, Reporter& r) {
  if (!allocation_counter_ready(r, "no-alloc")) return;
  auto o = make_observer(info, shape, opt);
  const bool images = o->wants_frame() || o->wants_overlay();
  SyntheticRun run(task_dim(shape));
  run.step(0);
  o->on_start(run.view(-1, RunState::Initialising, "", images));
  // Warm-up: the first cycles of each state size the observer's buffers.
  constexpr long kCycles = 400;
  for (long n = 0; n < 16; ++n) {
    run.step(n);
    o->on_cycle(run.view(n, state_at(n * 25, kCycles), "", images));
  }
  const AllocationCount c = count_allocations(
      [&] {
        for (long n = 16; n < kCycles; ++n) {
          run.step(n);
          o->on_cycle(run.view(n, state_at(n, kCycles), "", images));
        }
      },
      CountedThreads::Calling);
  o->on_finish(run.view(kCycles - 1, RunState::Stopped, "converged", images));
  report_allocations(r, "no-alloc",
                     fmt::format("{} on_cycle calls after 16 warm-up cycles{}", kCycles - 16,
                                 images ? " (with frame and overlay)" : ""),
                     c.allocations, c.frees, c.bytes);
}

// The time budget of one on_cycle: the trait on-cycle-budget=SECONDS, else
// a tenth of the period.
double cycle_budget(const ComponentInfo& info, std::string& how) {
  for (const auto& t : info.traits)
    if (t.rfind("on-cycle-budget=", 0) == 0) {
      try {
        const double b = std::stod(t.substr(16));
        if (b > 0) {
          how = "trait on-cycle-budget=" + t.substr(16);
          return b;
        }
      } catch (const std::exception&) {
      }
    }
  how = fmt::format("a tenth of the {} ms period (no on-cycle-budget trait)", num(kDt * 1e3));
  return 0.1 * kDt;
}

void check_time_budget(const ComponentInfo& info, const Shape& shape, const Options& opt, Reporter& r) {
  using Clock = std::chrono::steady_clock;
  // The budget holds where there is a deadline: in a wall-clock run.
  auto o = make_observer(info, shape, opt, softservo::Clock::Wall);
  const bool images = o->wants_frame() || o->wants_overlay();
  std::string how;
  const double budget = cycle_budget(info, how);
  SyntheticRun run(task_dim(shape));
  run.step(0);
  o->on_start(run.view(-1, RunState::Initialising, "", images));
  // 500 calls, or as many as 3 s allow (an observer that blocks for long).
  std::vector<double> took;
  took.reserve(500);
  const auto begin = Clock::now();
  for (long n = 0; n < 500 && std::chrono::duration<double>(Clock::now() - begin).count() < 3.0; ++n) {
    run.step(n);
    const auto t0 = Clock::now();
    o->on_cycle(run.view(n, state_at(n, 500), "", images));
    took.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
  }
  o->on_finish(run.view(static_cast<long>(took.size()) - 1, RunState::Stopped, "converged", images));
  double sum = 0;
  for (double t : took) sum += t;
  const double mean = sum / static_cast<double>(took.size());
  std::sort(took.begin(), took.end());
  const double median = took[took.size() / 2], worst = took.back();
  // Median and mean: one preemption of a loaded machine moves neither much,
  // an observer that blocks on every call (or on every tenth) moves both.
  r.verdict(median <= budget && mean <= budget, "time-budget",
            fmt::format("{} on_cycle calls: median {} ms, mean {} ms, max {} ms", took.size(), num(median * 1e3),
                        num(mean * 1e3), num(worst * 1e3)),
            fmt::format("median and mean ≤ {} ms ({}): the cycle waits for every observer", num(budget * 1e3), how));
}

}  // namespace

std::vector<Check> observer_checks() {
  return {
      {"run",
       "a whole run of views without frame or overlay (every state, a lost point, both stop reasons) is "
       "observed without an exception or a crash",
       check_run},
      {"images", "an observer that asks for the frame or the overlay survives views that carry them", check_images},
      {"no-alloc", "on_cycle makes no heap call on the calling thread after warm-up (queue to your own thread)",
       check_observer_no_alloc},
      {"time-budget",
       "on_cycle's median and mean time stay within the declared budget (trait on-cycle-budget=S; default a tenth "
       "of the period)",
       check_time_budget},
  };
}

}  // namespace softservo::conformance::detail

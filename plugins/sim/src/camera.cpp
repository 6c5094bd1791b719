// sim.camera: renders the simulated world at its camera's frame rate.
#include "sim/camera.hpp"

#include <exception>
#include <utility>

namespace softservo::sim {

using softservo::ParamSpec;

std::vector<ParamSpec> SimCamera::params() { return {}; }

SimCamera::SimCamera(const softservo::Context& ctx) : world_(world_of(ctx, "sim.camera")) {
  period_ = 1.0 / world_.camera().config().fps;
}

void SimCamera::start() {}

bool SimCamera::grab(double t, softservo::Frame& out) {
  if (failed_) std::rethrow_exception(std::exchange(failed_, nullptr));
  const bool first = index_ < 0;
  if (first) t_first_ = t;
  if (first || t >= t_first_ + (index_ + 1) * period_ - 1e-9) {
    current_ = (current_ + 1) % 3;
    if (defer_)
      world_.start_render(buf_[static_cast<std::size_t>(current_)]);
    else
      world_.render(buf_[static_cast<std::size_t>(current_)]);
    ++index_;
    ++rendered_;
    t_frame_ = t;
  }
  // (Deferred, the helper is woken by the frame itself, which nobody waits for at once.)
  if (const double dt = t - t_last_grab_;
      !defer_ && t_last_grab_ >= 0 && dt > 0 && t + dt >= t_first_ + (index_ + 1) * period_ - 1e-9)
    world_.prepare_render();
  t_last_grab_ = t;
  out.image = buf_[static_cast<std::size_t>(current_)];
  out.t = t_frame_;
  out.index = index_;
  return true;
}

void SimCamera::defer_pixels(bool on) {
  if (!on) finish_pixels();
  defer_ = on;
}

void SimCamera::finish_pixels() noexcept {
  try {
    world_.finish_render();
  } catch (...) {
    failed_ = std::current_exception();
  }
}

}  // namespace softservo::sim

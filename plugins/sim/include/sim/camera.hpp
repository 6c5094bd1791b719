// sim/camera.hpp — sim.camera, a camera: renders the world through its
// camera at the camera's fps. It finds the world through Context::world
// (world_of()).
#pragma once

#include "sim/world.hpp"

#include <softservo/camera.hpp>
#include <softservo/deferred_pixels.hpp>

#include <array>
#include <cstdint>
#include <exception>
#include <vector>

namespace softservo::sim {

class SimCamera final : public softservo::Camera, public softservo::DeferredPixels {
 public:
  static std::vector<softservo::ParamSpec> params();
  explicit SimCamera(const softservo::Context& ctx);
  void start() override;
  // Renders a new frame when a frame period has passed since the last one
  // (the first grab always renders), otherwise hands back the held frame.
  // Frames rotate through three buffers, so a consumer may keep the
  // previous frame's cv::Mat header across one grab. When the next grab
  // (one loop period on, as the last two grabs were apart) will render, the
  // renderer is told now (ElasticWorld::prepare_render). Deferred
  // (defer_pixels(true)), a new frame is drawn by the renderer's helper
  // thread from the scene as it is at the grab, while the caller steps the
  // world on: the same image, finished by finish_pixels() or the next grab.
  bool grab(double t, softservo::Frame& out) override;
  void defer_pixels(bool on) override;
  void finish_pixels() noexcept override;
  int width() const override { return world_.camera().config().width; }
  int height() const override { return world_.camera().config().height; }
  long frames_rendered() const { return rendered_; }

 private:
  ElasticWorld& world_;
  double period_;
  std::array<cv::Mat, 3> buf_;
  int current_ = -1;
  std::int64_t index_ = -1;
  double t_first_ = 0.0, t_frame_ = 0.0;
  double t_last_grab_ = -1.0;
  long rendered_ = 0;
  bool defer_ = false;
  std::exception_ptr failed_;  // of a deferred drawing, for the next grab
};

}  // namespace softservo::sim

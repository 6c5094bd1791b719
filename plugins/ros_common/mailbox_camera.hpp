// What `ros.camera` and `ros2.camera` are alike: a Camera whose frames come
// through a FrameMailbox (camera_core.hpp), with its keys, rules, log
// columns and input fault. A family's class adds the transport: its start()
// subscribes to common().topic and hands each message to frames().
#pragma once

#include "camera_core.hpp"

#include <softservo/camera.hpp>
#include <softservo/input_fault.hpp>

#include <string>
#include <vector>

namespace softservo::ros_common {

class MailboxCamera : public Camera, public InputFault {
 public:
  bool grab(double t, Frame& out) override { return frames_.grab(t, out); }
  int width() const override { return frames_.width(); }
  int height() const override { return frames_.height(); }
  const char* input_fault() const noexcept override { return frames_.input_fault(); }

  std::vector<std::string> log_columns() const override { return {"stamp", "age"}; }
  void log_values(VectorRef out) const override { frames_.log_values(out); }

  // The subscription's hand-over (tests deliver frames through it too).
  FrameMailbox& frames() { return frames_; }

 protected:
  explicit MailboxCamera(const CameraSettings& common) : common_(common), frames_(common_) {}
  const CameraSettings& common() const { return common_; }

 private:
  CameraSettings common_;
  FrameMailbox frames_;  // reads common_
};

}  // namespace softservo::ros_common

// An [[observers]] component (softservo/observer.hpp) seen by the loop as
// one more CycleObserver: it turns the loop's View into the SDK's
// ObserverView, draws the overlay for an observer that wants it (the same
// Overlay and ImageClock as --video), and keeps the observer's exceptions
// out of the loop — one that throws is disabled with one warning line and
// the run goes on (the contract in observer.hpp).
#pragma once

#include "observe/image_clock.hpp"
#include "observe/overlay.hpp"
#include "run/loop.hpp"

#include <opencv2/core/mat.hpp>

#include <memory>
#include <string>

namespace softservo::host {

class ComponentObserver final : public CycleObserver {
 public:
  ComponentObserver(const ObserverSlot& slot, const PipelineConfig& cfg);
  bool needs_frame() const override { return wants_frame_ || overlay_ != nullptr; }
  void on_start(const View& v) override;
  void on_cycle(const View& v) override;
  void on_finish(const View& v) override;
  bool disabled() const { return disabled_; }

 private:
  ObserverView translate(const View& v, RunState state, const cv::Mat* overlay) const;
  // Runs one hook; an exception disables the observer (one warning line).
  template <class Hook>
  void guarded(const char* hook, Hook&& call);
  // The overlay when one is due for this cycle (drawn into canvas_), else null.
  const cv::Mat* overlay_for(const View& v);

  std::shared_ptr<Observer> observer_;
  std::string name_;  // "[observers[0]] (ros.telemetry)", for the warning
  bool wants_frame_ = false;
  std::unique_ptr<Overlay> overlay_;  // only when the observer wants it
  ImageClock clock_;
  cv::Mat canvas_;
  bool disabled_ = false;
};

// The observer's run state of a cycle: exploring is initialising.
RunState run_state(Phase phase);

}  // namespace softservo::host

// The pipeline's [[observers]] (softservo/observer.hpp) as the host calls
// them: on_start before the first cycle, on_cycle in every cycle's record
// stage (run/control_cycle.hpp), on_finish once the robots are at rest.
//
// Each hook gets one ObserverView of the cycle's signals, with the camera
// frame for an observer that wants it and the host's overlay for one that
// wants that (drawn once per picture for all of them, on the ImageClock's
// moments, and in on_start and on_finish). An exception out of any hook
// disables that observer with one warning line, and the run, its outputs and
// the other observers go on (docs/architecture.md §2).
#pragma once

#include "config/pipeline_config.hpp"
#include "observe/image_clock.hpp"
#include "observe/overlay.hpp"
#include "run/cycle_signals.hpp"
#include "run/pipeline.hpp"

#include <opencv2/core/mat.hpp>

#include <optional>
#include <string>
#include <vector>

namespace softservo::host {

class ObserverSet {
 public:
  // Asks each observer what it wants (an exception there disables it too).
  ObserverSet(const Pipeline& p, const PipelineConfig& cfg);

  // Some observer reads the camera frame, or the overlay drawn from it: the
  // camera and tracker then stay in the control thread in wall-clock runs,
  // and the frame's pixels are finished before the observers run.
  bool reads_frame() const { return reads_frame_; }

  // `frame`: the camera's current frame, its pixels finished (null without
  // a camera, or when no observer reads it).
  void start(const CycleSignals& sig, const Frame* frame);
  // [loop] Cycle sig.n, after its command and its log row.
  void cycle(const CycleSignals& sig, const Frame* frame);
  // After the run: `stop_reason` is summary.json's.
  void finish(const CycleSignals& sig, const Frame* frame, const std::string& stop_reason);

 private:
  struct Entry {
    std::shared_ptr<Observer> observer;
    std::string name;  // "[observers[0]] (ros.telemetry)", for the warning
    bool wants_frame = false, wants_overlay = false, disabled = false;
  };
  using Hook = void (Observer::*)(const ObserverView&);
  // Runs one call into an observer; an exception disables it (one warning line).
  template <class Call>
  void guarded(Entry& e, const char* hook, Call&& call);
  // One hook of every observer still enabled, each with its view of the cycle.
  void call_all(Hook hook, const char* hook_name, const CycleSignals& sig, long cycle, RunState state,
                const char* stop_reason, VectorCRef u, const Frame* frame, const cv::Mat* overlay);
  // The overlay of this moment into canvas_ when an active observer wants it.
  const cv::Mat* draw_overlay(const CycleSignals& sig, const Frame* frame);

  std::vector<Entry> entries_;
  const Vector& target_;
  Vector zero_;  // u in on_start and on_finish
  bool reads_frame_ = false;
  std::optional<Overlay> overlay_;  // only when some observer wants it
  ImageClock clock_;
  cv::Mat canvas_;
};

// The observer's run state of a cycle: exploring is initialising.
RunState run_state(Phase phase);

}  // namespace softservo::host

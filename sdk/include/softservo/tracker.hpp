// softservo/tracker.hpp — turns frames into k image points with validity.
#pragma once

#include "softservo/camera.hpp"
#include "softservo/component.hpp"

namespace softservo {

// What a tracker may know besides the frame. Vision trackers ignore it;
// ground-truth and test trackers (which compute s from x) use it.
struct TrackContext {
  double t = 0.0;  // loop time, s
  VectorCRef x;    // current robot coordinates (stacked), R^m
};

class Tracker : public Component {
 public:
  ~Tracker() override;

  // Finds the initial points. `first` is the first frame, or nullptr when
  // the pipeline has no camera. Sets the point count k (resizes s). May
  // allocate and throw Error (e.g. "found 3 markers, expected 5").
  virtual void init(const Frame* first, const TrackContext& ctx, PointSet& s) = 0;

  // [acquire] Updates s (size fixed by init) from the newest frame (nullptr
  // without a camera). A point that cannot be followed reliably, or that is
  // outside the image, must be marked invalid — never clamped or guessed.
  // May allocate transiently inside a vision library; the heap must not
  // grow (component.hpp).
  virtual void track(const Frame* frame, const TrackContext& ctx, PointSet& s) = 0;

  // k. Before init(): the number the configuration implies, or -1 when only
  // the first frame can tell (the host then checks point indices after init).
  virtual int point_count() const = 0;
};

}  // namespace softservo

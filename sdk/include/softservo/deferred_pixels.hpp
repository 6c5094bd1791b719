// softservo/deferred_pixels.hpp — two optional second interfaces that let a
// frame's pixels be finished after grab() returns, so that drawing or
// decoding them overlaps the rest of the control cycle. Since API minor 4.
//
// A camera that produces its pixels on a thread of its own (a renderer, a
// decoder) can return from grab() as soon as the frame's time and index are
// known, and leave the pixels to that thread until someone reads them:
//
//   class MyCamera final : public softservo::Camera, public softservo::DeferredPixels {
//     void defer_pixels(bool on) override;
//     void finish_pixels() noexcept override;
//   };
//
// A tracker whose points never come from the pixels (ground truth read from
// a simulated world, a test tracker computing s from x) says so:
//
//   class MyTruth final : public softservo::Tracker, public softservo::PixelFree {};
//
// What the host does (it finds both by dynamic_cast; the type information
// lives in the SDK library, so it works across dlopen):
//   1. the first frame (for Tracker::init) is grabbed finished, as always;
//   2. when the camera and the tracker are called from the control thread,
//      it calls defer_pixels(true) before the first cycle;
//   3. from then on, it calls finish_pixels() after a grab() and before
//      anything reads that frame's pixels: the tracker's track() (not when
//      the tracker is PixelFree), the observers that want the frame or the
//      overlay (--video, --display, [[observers]] ...);
//   4. without a reader in a cycle, the pixels are never waited for; the
//      camera finishes a frame itself before it starts the next.
// Anyone else who calls grab() (a test, a tool) gets finished frames, as
// camera.hpp says, unless it too calls defer_pixels(true).
#pragma once

namespace softservo {

class DeferredPixels {
 public:
  virtual ~DeferredPixels();

  // Off (the default): every grab() returns a finished frame. On: grab()
  // may return while the pixels are still being made; Frame::t and
  // Frame::index are final at once, and the image already has its size and
  // type (and its buffer, which must not move until the frame is finished).
  // Called outside the loop, from the thread that grabs.
  virtual void defer_pixels(bool on) = 0;

  // [loop] Returns once the pixels of the frame the last grab() returned are
  // complete (at once when they are, or when none is pending); the calling
  // thread may do part of the work. Must not throw: a failure of the
  // deferred work is reported by the next grab() (false, or an Error), the
  // pixels left in any state.
  virtual void finish_pixels() noexcept = 0;
};

// A tracker that never reads Frame::image (it may read the frame's t and
// index). The host then never waits for deferred pixels on its behalf.
class PixelFree {
 public:
  virtual ~PixelFree();
};

}  // namespace softservo

// The camera's and the tracker's refusals of their input
// (softservo/input_fault.hpp), asked right after grab() and track() on the
// thread that called them, and kept as one line in a fixed buffer: the
// acquisition thread hands it over without allocating.
#pragma once

#include "run/pipeline.hpp"

#include <array>

namespace softservo {
class InputFault;
}

namespace softservo::host {

// "camera input refused: ..." or "tracker input refused: ...", cut to fit.
struct RefusalText {
  std::array<char, 384> text{};
  const char* c_str() const { return text.data(); }
};

class InputWatch {
 public:
  explicit InputWatch(const Pipeline& p);
  // True, with the reason in `out`, when the camera (tracker) has refused
  // its input. Nothing allocates.
  bool camera_refused(RefusalText& out) const;
  bool tracker_refused(RefusalText& out) const;

 private:
  const InputFault* camera_;   // nullptr: the camera cannot say
  const InputFault* tracker_;  // nullptr: the tracker cannot say
};

}  // namespace softservo::host

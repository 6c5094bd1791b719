#include "run/input_refusal.hpp"

#include "softservo/input_fault.hpp"

#include <cstdio>

namespace softservo::host {

namespace {
bool refused(const InputFault* who, const char* kind, RefusalText& out) {
  const char* why = who ? who->input_fault() : nullptr;
  if (!why) return false;
  std::snprintf(out.text.data(), out.text.size(), "%s input refused: %s", kind, why);
  return true;
}
}  // namespace

InputWatch::InputWatch(const Pipeline& p)
    : camera_(dynamic_cast<const InputFault*>(p.camera.get())),
      tracker_(dynamic_cast<const InputFault*>(p.tracker.get())) {}

bool InputWatch::camera_refused(RefusalText& out) const { return refused(camera_, "camera", out); }
bool InputWatch::tracker_refused(RefusalText& out) const { return refused(tracker_, "tracker", out); }

}  // namespace softservo::host

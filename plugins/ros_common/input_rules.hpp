// The rules every ROS input of softservo obeys, in both families: a message
// that breaks one is refused — never used, never guessed around — and the
// component that read it makes the run stop on a fault (ros.camera and
// ros.points through softservo/input_fault.hpp, ros.velocity's next
// command()), with zero velocity to the robots and the rule in the
// stop reason.
//
// Header stamps. A stamp of 0 (sec = nanosec = 0) is "none": the arrival
// counts. Otherwise the stamp is refused when its nanosec is not below 10^9
// (not a time), when it lies more than `max_stamp_lead` s ahead of this
// machine's wall clock (a publisher's clock running ahead: its frame times
// would be in the future), or more than `max_stamp_age` s behind it (a bag
// replayed with its recording's stamps, a clock far behind, a message held
// up for that long); max_stamp_age = 0 leaves the age unchecked.
//
// Images (image_encoding.hpp decodes them): see decode_image() — an unknown
// encoding, a width or height of 0 or above kMaxImageSide, a step shorter
// than a row or not a whole number of channels, data of another length than
// step × height, or more than kMaxImageBytes, are refused.
#pragma once

#include <softservo/settings.hpp>

#include <cstdint>
#include <string>

namespace softservo::ros_common {

struct StampRules {
  double max_stamp_age = 1.0, max_stamp_lead = 0.1;
  static const SettingsSpec<StampRules>& spec();
};

// A header stamp as on the wire (ROS 1: uint32 sec, nsec; ROS 2: int32 sec,
// uint32 nanosec).
struct Stamp {
  std::int64_t sec = 0;
  std::uint32_t nanosec = 0;
  bool none() const { return sec == 0 && nanosec == 0; }
  double seconds() const { return static_cast<double>(sec) + 1e-9 * static_cast<double>(nanosec); }
};

// "" when `stamp` may be used at wall time `now` (s since the epoch), else
// why not, e.g. "header stamp 2.5 s in the future (max_stamp_lead 0.1 s)".
std::string stamp_refusal(const Stamp& stamp, double now, const StampRules& rules);

}  // namespace softservo::ros_common

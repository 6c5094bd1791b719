// The wall clock as the ROS parts log it. ROS 1 and ROS 2 stamp messages
// with the system clock (no simulated time here), so a frame's stamp and the
// time a command was handed over are compared on that clock.
#pragma once

namespace softservo::ros_common {

// Seconds since the epoch, now (std::chrono::system_clock).
double wall_now();

// A whole second of the wall clock, fixed for the process at its first
// call. Log columns that carry wall-clock times are written relative to it:
// the log's 10 significant digits would round an absolute time (1.8e9 s) to
// the second.
double log_epoch();

}  // namespace softservo::ros_common

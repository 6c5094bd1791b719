// The one ROS node of a process, shared by every ros.* component in it.
//
// roscpp allows one node per process: the first component that starts
// calls ::ros::init (without roscpp's SIGINT handler — the host owns SIGINT
// and SIGTERM and stops the robots itself) and starts a spinner thread that
// runs every subscription callback. The node lives until the process ends:
// roscpp cannot be initialised twice, and the plugin library is linked with
// -z nodelete so roscpp's threads never outlive its code.
//
// No ROS header here: the components include ROS in their .cpp only.
#pragma once

#include <string>

namespace softservo::ros {

// Starts the node if needed and waits up to `master_timeout` seconds for
// the ROS master (ROS_MASTER_URI), polling softservo::stop_requested().
// Throws Error naming the master URI when there is none, Interrupted on a
// stop request. Called from start(), never from a constructor: a component
// constructs (and `softservo inspect`, `validate` and conformance work)
// without a master.
void ensure_node(double master_timeout, const char* who);

// The master URI the node uses (ROS_MASTER_URI, or ROS's default).
std::string master_uri();

}  // namespace softservo::ros

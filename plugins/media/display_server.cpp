#include "display_server.hpp"

#include <xcb/xcb.h>

#include <cstdlib>
#include <mutex>

namespace softservo::media {

std::string display_unreachable() {
  const char* display = std::getenv("DISPLAY");
  if (!display || !*display) return "DISPLAY is not set";
  // The first connection that works is kept for the life of the process:
  // an X server started without -noreset (Xvfb, xvfb-run) resets when its
  // last client leaves, and a connection asked for during the reset — Qt's
  // a moment later — fails, which Qt answers by aborting the process.
  static std::mutex mutex;
  static xcb_connection_t* held = nullptr;
  static std::string held_for;
  const std::lock_guard<std::mutex> lock(mutex);
  if (held && held_for == display && xcb_connection_has_error(held) == 0) return "";
  if (held) xcb_disconnect(held);
  held = xcb_connect(display, nullptr);
  if (xcb_connection_has_error(held) == 0) {
    held_for = display;
    return "";
  }
  xcb_disconnect(held);  // also a connection in error, as xcb asks
  held = nullptr;
  return "no X server answers at DISPLAY=" + std::string(display);
}

}  // namespace softservo::media

// Whether a window can be opened: OpenCV's HighGUI uses Qt's xcb platform,
// and Qt aborts the whole process (qFatal) when it cannot reach the X
// server — an unset, empty or stale DISPLAY, a server that went away. So
// media.display tries the connection itself first, and refuses with a
// reason instead of letting a window request end the run.
#pragma once

#include <string>

namespace softservo::media {

// Empty when an X server answers at $DISPLAY; else why not, in one line.
// The connection that answered stays open (display_server.cpp says why).
std::string display_unreachable();

}  // namespace softservo::media

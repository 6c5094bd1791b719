// The container and codec of a video file, chosen by its name: .mp4 gets
// MPEG-4 Part 2 ('mp4v'), anything else Motion-JPEG ('MJPG', for .avi).
// OpenCV picks the container by the extension; for a name it cannot write
// (x.txt) it throws a many-line assertion at the first frame, so the name is
// tried once, before the run, instead.
#pragma once

#include <string>

namespace softservo::media {

int video_fourcc(const std::string& path);

// True when OpenCV can open a video writer for a file of this name. Tried
// on a file of the same extension in the temporary directory (removed
// again), quietly: nothing is written where the video will go.
bool can_write_video_named(const std::string& path, double fps);

}  // namespace softservo::media

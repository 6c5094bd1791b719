// The media plugin library: the observers that write images and videos and
// open windows. OpenCV's imgcodecs, videoio and highgui (with FFmpeg,
// GStreamer and Qt, about 240 libraries) are linked here and nowhere else,
// so the host starts in tens of milliseconds and loads them only for a
// pipeline that names one of these components (or an option that appends
// one: --video, --snapshot, --record, --display; --pick uses media.display).
#include "display_observer.hpp"
#include "record_observer.hpp"
#include "snapshot_observer.hpp"
#include "video_observer.hpp"

#include <softservo/plugin.hpp>

SOFTSERVO_PLUGIN(softservo_media,
                 softservo::describe<softservo::media::VideoObserver>(
                     "media.video", "1.0.0", "the overlay (frame, tracked points, targets, error) as a video file",
                     softservo::media::VideoObserver::params()),
                 softservo::describe<softservo::media::SnapshotObserver>(
                     "media.snapshot", "1.0.0",
                     "the overlay of the run's first and last moments as first.png, last.png",
                     softservo::media::SnapshotObserver::params()),
                 softservo::describe<softservo::media::RecordObserver>(
                     "media.record", "1.0.0", "every camera frame, lossless, for replay by the `video` camera",
                     softservo::media::RecordObserver::params()),
                 softservo::describe<softservo::media::DisplayObserver>(
                     "media.display", "1.0.0", "a live window of the overlay; also the window of `run --pick`",
                     softservo::media::DisplayObserver::params(), {"needs-display"}))

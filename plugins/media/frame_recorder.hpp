// frame_recorder.hpp — saves the frames a pipeline saw (media.record,
// `run --record DIR`) so that the `video` camera can replay them and a
// session can be re-tracked offline.
//
// Layout of DIR (the `video` camera reads exactly this):
//   DIR/frame_000000.png, frame_000001.png, ...   lossless, grey or BGR as seen
//   DIR/index.csv   header "index,t,file", then one line per saved frame:
//                   the frame's index, its time t printed with 17 significant
//                   digits (it reads back as the same double), its file name.
// A frame is saved once: repeated grabs of the same frame (a camera slower
// than the loop) are skipped by index.
//
// record() encodes and writes a PNG (a few ms at 640×480): it is not
// real-time safe, and media.record (record_observer.hpp) calls it on its
// writer thread only.
#pragma once

#include <softservo/camera.hpp>

#include <cstdint>
#include <fstream>
#include <string>

namespace softservo::media {

class FrameRecorder {
 public:
  // Creates DIR (and its parents). Throws Error when it cannot, or when DIR
  // already holds a recording (index.csv): recordings are never mixed.
  explicit FrameRecorder(const std::string& dir);
  ~FrameRecorder();
  FrameRecorder(const FrameRecorder&) = delete;
  FrameRecorder& operator=(const FrameRecorder&) = delete;

  // Saves f unless it is the frame saved last (same index) or empty.
  // Returns false on an I/O failure; error() says why. Never throws.
  bool record(const Frame& f);

  // Flushes and closes the index; further record() calls fail.
  void close();

  std::int64_t frames_written() const { return written_; }
  const std::string& error() const { return error_; }
  const std::string& dir() const { return dir_; }

 private:
  std::string dir_;
  std::ofstream index_;
  std::int64_t last_index_ = -1;
  std::int64_t written_ = 0;
  std::string error_;
};

}  // namespace softservo::media

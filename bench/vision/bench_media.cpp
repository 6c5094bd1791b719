// What the media observers cost the control thread, and how fast their
// writer threads go: PictureWriter::push of a 640×480 BGR picture (the copy
// into a preallocated slot, all on_cycle does), and the pictures per second
// the writer thread encodes as a Motion-JPEG video and as PNG files (the
// encoders of media.video and media.record). A 30 fps camera needs 30/s; in
// wall-clock time slower encoding drops pictures, in virtual time it slows
// the run to the encoder's pace. Printed, never asserted.
#include "frame_recorder.hpp"
#include "picture_writer.hpp"
#include "video_format.hpp"

#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <thread>
#include <vector>

using namespace softservo;
using namespace softservo::media;
using SteadyClock = std::chrono::steady_clock;
namespace fs = std::filesystem;

namespace {

cv::Mat scene(int i) {
  cv::Mat img(480, 640, CV_8UC3, cv::Scalar(200, 200, 200));
  cv::circle(img, {100 + (i * 7) % 440, 240}, 20, cv::Scalar(0, 120, 0), -1);
  cv::putText(img, std::to_string(i), {20, 40}, cv::FONT_HERSHEY_SIMPLEX, 1.0, cv::Scalar(0, 0, 0), 2);
  return img;
}

// Pushes `n` pictures (virtual time: nothing dropped) and reports the time
// of a push that finds room and the writer's rate.
void run(const char* what, const PictureWriter::Sink& sink, int n) {
  std::vector<cv::Mat> pictures;
  for (int i = 0; i < 16; ++i) pictures.push_back(scene(i));
  PictureWriter writer(16, Clock::Virtual);
  writer.start(sink);
  // The first push sizes the slots (on_start's, in a run); then the ring
  // drains, and the next 16 pushes find room: the copy alone.
  writer.push(pictures[0], 0, 0.0);
  std::this_thread::sleep_for(std::chrono::seconds(1));
  std::vector<double> copies;
  const auto t0 = SteadyClock::now();
  for (int i = 1; i <= n; ++i) {
    const auto p0 = SteadyClock::now();
    writer.push(pictures[static_cast<std::size_t>(i) % pictures.size()], i, i / 30.0);
    if (i <= 15) copies.push_back(std::chrono::duration<double, std::micro>(SteadyClock::now() - p0).count());
  }
  writer.finish();
  const double s = std::chrono::duration<double>(SteadyClock::now() - t0).count();
  std::sort(copies.begin(), copies.end());
  std::printf("%-34s push (copy into a slot) median %6.1f us, max %6.1f us; writer %6.1f pictures/s\n", what,
              copies[copies.size() / 2], copies.back(), n / s);
}

}  // namespace

int main() {
  const fs::path dir = fs::temp_directory_path() / "softservo-bench-media";
  fs::remove_all(dir);
  fs::create_directories(dir);
  constexpr int kPictures = 300;
  cv::VideoWriter video;
  const std::string avi = (dir / "bench.avi").string();
  run(
      "media.video (MJPG .avi, 640x480)",
      [&](const Picture& p) {
        if (!video.isOpened()) video.open(avi, video_fourcc(avi), 30.0, p.image.size(), true);
        video.write(p.image);
      },
      kPictures);
  video.release();
  FrameRecorder recorder((dir / "frames").string());
  run(
      "media.record (PNG level 1, 640x480)",
      [&](const Picture& p) {
        recorder.record(Frame{p.image, p.t, p.index});
      },
      kPictures);
  recorder.close();
  fs::remove_all(dir);
}

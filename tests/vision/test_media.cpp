// The media observers (plugins/media): the picture writer's rule when its
// buffer is full (virtual time waits, wall-clock time drops, a failing sink
// stops it), and whole runs through the host with --video, --snapshot and
// --record: the options become [[observers]] tables in config.toml, a video
// of a simulated run has one picture per camera frame however small its
// buffer, and running the resolved config.toml again repeats the run.
#include "../command_runner.hpp"
#include "../text_file.hpp"
#include "picture_writer.hpp"

#include <doctest/doctest.h>

#include <opencv2/videoio.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <future>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <vector>

using namespace softservo;
using softservo::media::Picture;
using softservo::media::PictureWriter;
using softservo::testing::read_text;
using softservo::testing::run_command;
namespace fs = std::filesystem;

namespace {

// A sink that records which pictures it wrote and, until released, blocks
// on the first one: the writer is "behind" for exactly as long as the test says.
struct HeldSink {
  std::promise<void> release;
  std::shared_future<void> released{release.get_future().share()};
  std::mutex mutex;
  std::vector<std::int64_t> written;
  void operator()(const Picture& p) {
    released.wait();
    std::lock_guard<std::mutex> lock(mutex);
    written.push_back(p.index);
  }
};

const cv::Mat kImage(48, 64, CV_8UC3, cv::Scalar(10, 20, 30));

std::string host() { return std::string(SOFTSERVO_BINARY_DIR) + "/bin/softservo"; }
std::string out_dir(const std::string& name) {
  const std::string d = std::string(SOFTSERVO_BINARY_DIR) + "/test-runs/media-" + name;
  fs::remove_all(d);
  return d;
}
std::string vision_config() { return std::string(SOFTSERVO_SOURCE_DIR) + "/configs/sim_point_2dof_vision.toml"; }

long video_frames(const std::string& path) {
  cv::VideoCapture in(path);
  if (!in.isOpened()) return -1;
  long n = 0;
  cv::Mat f;
  while (in.read(f)) ++n;
  return n;
}

long lines_of(const std::string& path) {
  const std::string text = read_text(path);
  return static_cast<long>(std::count(text.begin(), text.end(), '\n'));
}

}  // namespace

TEST_CASE("picture writer, virtual time: a full buffer waits for the writer and nothing is lost") {
  HeldSink sink;
  PictureWriter writer(2, Clock::Virtual);
  writer.start([&](const Picture& p) { sink(p); });
  std::atomic<int> pushed{0};
  std::thread producer([&] {
    for (int i = 0; i < 10; ++i) {
      CHECK(writer.push(kImage, i, 0.1 * i));
      ++pushed;
    }
  });
  // The writer holds picture 0, the ring two more: the producer is held at the fourth.
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  CHECK(pushed.load() <= 3);
  sink.release.set_value();
  producer.join();
  writer.finish();
  CHECK(writer.dropped() == 0);
  CHECK(writer.pushed() == 10);
  CHECK(sink.written == std::vector<std::int64_t>{0, 1, 2, 3, 4, 5, 6, 7, 8, 9});
}

TEST_CASE("picture writer, wall clock: a full buffer drops the picture and counts it, never waits") {
  HeldSink sink;
  PictureWriter writer(2, Clock::Wall);
  writer.start([&](const Picture& p) { sink(p); });
  for (int i = 0; i < 10; ++i) CHECK(writer.push(kImage, i, 0.1 * i));  // returns at once: the sink is held
  sink.release.set_value();
  writer.finish();
  // The first two filled the ring (the writer held the first in its sink); eight found it full.
  CHECK(writer.pushed() == 10);
  CHECK(writer.dropped() == 8);
  CHECK(sink.written == std::vector<std::int64_t>{0, 1});
}

TEST_CASE("picture writer: a sink that fails stops the writer, and push says so") {
  for (const Clock clock : {Clock::Virtual, Clock::Wall}) {
    CAPTURE(to_string(clock));
    PictureWriter writer(4, clock);
    std::atomic<int> written{0};
    writer.start([&](const Picture& p) {
      if (p.index == 3) throw std::runtime_error("cannot write frame 3: No space left on device\nmore detail");
      ++written;
    });
    bool refused = false;
    for (int i = 0; i < 200 && !refused; ++i) {
      refused = !writer.push(kImage, i, 0.0);
      if (!refused) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    writer.finish();
    CHECK(refused);
    CHECK(writer.failed());
    CHECK(writer.error() == "cannot write frame 3: No space left on device");  // its first line
    CHECK(written.load() == 3);
  }
}

TEST_CASE("--video, --snapshot, --record: [[observers]] in config.toml; in virtual time every frame is kept") {
  const std::string out = out_dir("run");
  const std::string video = out + "-video.avi", frames = out + "-frames";
  fs::remove_all(frames);
  const auto run = run_command(host() + " run " + vision_config() + " --quiet --out " + out + " --video " + video +
                               " --snapshot --record " + frames + " --set task.duration=3.0 --set task.tolerance=0.01");
  INFO(run.output);
  REQUIRE(run.exit_code == 1);  // a tolerance nobody reaches: the run times out at 3 s
  const std::string cfg = read_text(out + "/config.toml");
  for (const char* plugin : {"media.video", "media.snapshot", "media.record"})
    CHECK(cfg.find("plugin = '" + std::string(plugin) + "'") != std::string::npos);
  CHECK(fs::exists(out + "/first.png"));
  CHECK(fs::exists(out + "/last.png"));
  // sim.camera renders at 30 fps: 3 s are 91 frames (t = 0, 1/30, ..., 3).
  const long recorded = lines_of(frames + "/index.csv") - 1;
  CHECK(recorded == 91);
  CHECK(video_frames(video) == recorded);  // one picture per camera frame, none lost
  MESSAGE(recorded << " frames recorded, " << video_frames(video) << " in the video");
}

TEST_CASE("running the resolved config.toml again repeats the run, its video and its recording") {
  const std::string first = out_dir("first"), again = out_dir("again");
  const std::string video = first + "-video.avi", frames = first + "-frames";
  fs::remove_all(frames);
  const auto run = run_command(host() + " run " + vision_config() + " --quiet --out " + first + " --video " + video +
                               " --record " + frames + " --set task.duration=2.0");
  REQUIRE_MESSAGE(run.exit_code <= 1, run.output);
  const long frames_first = lines_of(frames + "/index.csv");
  const long video_first = video_frames(video);
  // The same file: the video is written again, the recording (its own
  // earlier output) replaced with --force, the log identical.
  const auto rerun = run_command(host() + " run " + first + "/config.toml --quiet --force --out " + again);
  REQUIRE_MESSAGE(rerun.exit_code == run.exit_code, rerun.output);
  CHECK(read_text(again + "/log.csv") == read_text(first + "/log.csv"));
  CHECK(lines_of(frames + "/index.csv") == frames_first);
  CHECK(video_frames(video) == video_first);
  // Without --force the recording of the first run is not overwritten.
  const auto refused = run_command(host() + " run " + first + "/config.toml --quiet --out " + out_dir("refused"));
  CHECK(refused.exit_code == 2);
  CHECK(refused.output.find(frames + " holds an earlier recording") != std::string::npos);
}

TEST_CASE("media tables in the pipeline file: the run's directory by default, and a buffer of one loses nothing") {
  const std::string out = out_dir("in-file");
  const std::string extra = out + ".toml";
  // The vision task with its own media.video and media.record at their
  // default paths, each with a one-picture buffer: in virtual time the
  // loop waits for the encoders whenever they are behind.
  std::ofstream(extra) << read_text(vision_config())
                       << "\n[[observers]]\nplugin = \"media.video\"\nbuffer = 1\n"
                          "\n[[observers]]\nplugin = \"media.record\"\nbuffer = 1\n";
  const auto run = run_command(host() + " run " + extra + " --quiet --out " + out + " --set task.duration=1.0");
  REQUIRE_MESSAGE(run.exit_code <= 1, run.output);
  CHECK(video_frames(out + "/video.avi") == 31);
  CHECK(lines_of(out + "/frames/index.csv") == 32);  // header + 31 frames
  // Both are the run's own files: --force replaces them; without it the directory is refused.
  CHECK(run_command(host() + " run " + extra + " --quiet --out " + out + " --set task.duration=1.0").exit_code == 2);
  CHECK(
      run_command(host() + " run " + extra + " --quiet --force --out " + out + " --set task.duration=1.0").exit_code <=
      1);
}

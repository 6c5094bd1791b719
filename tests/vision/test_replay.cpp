// Cameras: a recording made by FrameRecorder is replayed by `video` frame
// for frame and timestamp for timestamp, and a tracker fed the replay
// reproduces the live points exactly; image sequences, loops, the end of a
// stream, and the errors of a missing source or camera.
#include "device_camera.hpp"
#include "frame_recorder.hpp"
#include "lucas_kanade.hpp"
#include "markers.hpp"
#include "video_camera.hpp"
#include "vision_support.hpp"

#include <doctest/doctest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include <filesystem>
#include <fstream>

using namespace softservo;
using namespace vision_test;
namespace fs = std::filesystem;

namespace {

std::string fresh_dir(const std::string& name) {
  const fs::path d = fs::path(SOFTSERVO_BINARY_DIR) / "test-output" / name;
  fs::remove_all(d);
  fs::create_directories(d.parent_path());
  return d.string();
}

bool same_image(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && cv::norm(a, b, cv::NORM_INF) == 0;
}

const Eigen::VectorXd kNoX = Eigen::VectorXd::Zero(0);

}  // namespace

TEST_CASE("a recorded run replays exactly, and the tracker reproduces the recorded points") {
  for (bool bgr : {false, true}) {
    const std::string dir = fresh_dir(bgr ? "record_bgr" : "record_grey");
    SpongeOptions o;
    o.frames = 40;
    o.bgr = bgr;
    SyntheticSponge sponge(o);
    trackers::LucasKanadeTracker live(context_for(trackers::LucasKanadeTracker::params()));

    // Live: a 30 fps camera read by a 250 Hz loop, as the host does it: the
    // camera returns the same frame for several cycles; the recorder saves
    // each frame once; times are irregular, as real capture times are.
    std::vector<Frame> seen;
    std::vector<PointSet> live_s;
    {
      media::FrameRecorder rec(dir);
      Frame f;
      std::vector<cv::Point2d> truth;
      std::vector<int> drawn;
      PointSet s;
      for (int n = 0; n < o.frames; ++n) {
        sponge.render(n, f, truth, drawn);
        f.t = n / 30.0 + 0.0013 * std::sin(n);  // jittered capture time
        for (int cycle = 0; cycle < 3; ++cycle) REQUIRE(rec.record(f));
        if (n == 0)
          live.init(&f, TrackContext{f.t, kNoX}, s);
        else
          live.track(&f, TrackContext{f.t, kNoX}, s);
        seen.push_back(Frame{f.image.clone(), f.t, f.index});
        live_s.push_back(s);
      }
      CHECK(rec.frames_written() == o.frames);
    }

    // Replay through the camera plugin class.
    cameras::VideoCamera cam(context_for(cameras::VideoCamera::params(), {{"path", dir}}));
    cam.start();
    CHECK(cam.frame_count() == o.frames);
    CHECK(cam.width() == 640);
    trackers::LucasKanadeTracker replay(context_for(trackers::LucasKanadeTracker::params()));
    Frame g;
    PointSet s;
    int n = 0;
    // The loop asks at its own times (4 ms period); each recorded frame must
    // come back at the first cycle at or after its time.
    const double period = 0.004;
    for (int cycle = 0; n < o.frames; ++cycle) {
      const double t = cycle * period;
      REQUIRE(cam.grab(t, g));
      if (g.index != n) continue;  // not its time yet: same frame held, checked below
      INFO("frame ", n);
      CHECK(g.t == seen[n].t);  // bit-exact timestamp
      CHECK(g.index == seen[n].index);
      CHECK(same_image(g.image, seen[n].image));
      if (n == 0)
        replay.init(&g, TrackContext{t, kNoX}, s);
      else
        replay.track(&g, TrackContext{t, kNoX}, s);
      CHECK(s.valid == live_s[n].valid);
      CHECK((s.uv - live_s[n].uv).cwiseAbs().maxCoeff() == 0.0);
      ++n;
      // Held frames: the next cycles before the next frame's time return the same index.
      if (n < o.frames && (cycle + 1) * period < seen[n].t) {
        Frame h = g;
        REQUIRE(cam.grab((cycle + 1) * period, h));
        CHECK(h.index == g.index);
      }
    }
    // The stream ends one frame interval after the last frame.
    CHECK_FALSE(cam.grab(seen.back().t + 0.2, g));
  }
}

TEST_CASE("a recording folder is never overwritten") {
  const std::string dir = fresh_dir("record_twice");
  { media::FrameRecorder rec(dir); }
  CHECK_THROWS_AS(media::FrameRecorder{dir}, Error);
}

TEST_CASE("a recording's index.csv: columns by name, CRLF, quoted names, a cut last line, errors by line") {
  const std::string dir = fresh_dir("index_csv");
  fs::create_directories(dir);
  for (const char* name : {"a.png", "b, with comma.png", "c.png"})
    cv::imwrite(dir + "/" + name, cv::Mat(8, 8, CV_8U, cv::Scalar(name[0])));
  auto index = [&](const std::string& text) { std::ofstream(dir + "/index.csv", std::ios::binary) << text; };
  auto frames = [&]() {
    cameras::VideoCamera cam(context_for(cameras::VideoCamera::params(), {{"path", dir}}));
    cam.start();
    return cam.frame_count();
  };
  auto error_of = [&]() {
    try {
      frames();
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  // Columns in another order, an extra one, CRLF, a quoted file name with a comma.
  index("t,file,index,note\r\n0,a.png,0,x\r\n0.1,\"b, with comma.png\",1,y\r\n");
  CHECK(frames() == 2);
  // A kill mid-line leaves a cut last line: the frames before it replay.
  index("index,t,file\n0,0,a.png\n1,0.1,c.png\n2,0.2,c.p");
  CHECK(frames() == 2);
  // A hand-made index without its last line break keeps that frame.
  index("index,t,file\n0,0,a.png\n1,0.1,c.png");
  CHECK(frames() == 2);
  index("index,t,file\n0,0,a.png\n1,zero,c.png\n");
  CHECK(error_of().find("index.csv:3: expected index,t,file") != std::string::npos);
  index("index,t,file\n0,0.5,a.png\n1,0.1,c.png\n");
  CHECK(error_of().find("index.csv:3: t = 0.1 s is before the previous frame's") != std::string::npos);
  index("frame,time,path\n0,0,a.png\n");
  CHECK(error_of().find("index.csv:1: expected the columns index,t,file") != std::string::npos);
  index("index,t,file\n");
  CHECK(error_of().find("holds no frames") != std::string::npos);
  index("");
  CHECK(error_of().find("index.csv is empty") != std::string::npos);
}

TEST_CASE("image sequences: printf pattern and folder, fps, loop") {
  const std::string dir = fresh_dir("sequence");
  fs::create_directories(dir);
  for (int i = 1; i <= 5; ++i) {
    cv::Mat img(48, 64, CV_8U, cv::Scalar(i * 40));
    char name[64];
    std::snprintf(name, sizeof name, "/img_%03d.png", i);
    cv::imwrite(dir + name, img);
  }
  SUBCASE("pattern, counted from 1, at 10 fps") {
    cameras::VideoCamera cam(
        context_for(cameras::VideoCamera::params(), {{"path", dir + "/img_%03d.png"}, {"fps", 10.0}}));
    cam.start();
    CHECK(cam.frame_count() == 5);
    Frame f;
    REQUIRE(cam.grab(0.0, f));
    CHECK(f.index == 0);
    CHECK(f.image.at<std::uint8_t>(0, 0) == 40);
    REQUIRE(cam.grab(0.25, f));  // frame 2 shows from 0.2 s to 0.3 s
    CHECK(f.index == 2);
    CHECK(f.t == doctest::Approx(0.2));
    CHECK(f.image.at<std::uint8_t>(0, 0) == 120);
    REQUIRE(cam.grab(0.49, f));
    CHECK(f.index == 4);
    CHECK_FALSE(cam.grab(0.5, f));  // the end
  }
  SUBCASE("folder, looping: indices and times keep increasing") {
    cameras::VideoCamera cam(
        context_for(cameras::VideoCamera::params(), {{"path", dir}, {"fps", 10.0}, {"loop", true}, {"preload", true}}));
    cam.start();
    Frame f;
    REQUIRE(cam.grab(0.51, f));
    CHECK(f.index == 5);
    CHECK(f.t == doctest::Approx(0.5));
    CHECK(f.image.at<std::uint8_t>(0, 0) == 40);
    REQUIRE(cam.grab(1.75, f));
    CHECK(f.index == 17);
    CHECK(f.image.at<std::uint8_t>(0, 0) == 120);
  }
}

TEST_CASE("a video file plays at its own frame rate") {
  const std::string dir = fresh_dir("videofile");
  fs::create_directories(dir);
  const std::string file = dir + "/clip.avi";
  cv::VideoWriter w(file, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 25.0, cv::Size(64, 48), true);
  if (!w.isOpened()) {
    MESSAGE("this OpenCV cannot write MJPG/AVI: video-file playback not exercised");
    return;
  }
  for (int i = 0; i < 10; ++i) w.write(cv::Mat(48, 64, CV_8UC3, cv::Scalar(i * 25, i * 25, i * 25)));
  w.release();
  cameras::VideoCamera cam(context_for(cameras::VideoCamera::params(), {{"path", file}}));
  cam.start();
  CHECK(cam.frame_count() == 10);
  Frame f;
  REQUIRE(cam.grab(0.13, f));  // 25 fps: frame 3 from 0.12 s
  CHECK(f.index == 3);
  CHECK(std::abs(f.image.at<cv::Vec3b>(10, 10)[0] - 75) <= 4);  // MJPG is lossy
  REQUIRE(cam.grab(0.05, f) == true);                           // going back in time (a new run) rewinds
  CHECK(f.index == 1);
  CHECK_FALSE(cam.grab(0.40, f));
}

TEST_CASE("missing sources and cameras say what is missing") {
  auto message = [](auto&& fn) {
    try {
      fn();
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  cameras::VideoCamera v(context_for(cameras::VideoCamera::params(), {{"path", std::string("no/such/clip.mp4")}}));
  CHECK(message([&] { v.start(); }).find("no such file no/such/clip.mp4") != std::string::npos);
  cameras::DeviceCamera d(context_for(cameras::DeviceCamera::params(), {{"device", std::string("/dev/video97")}}));
  CHECK(message([&] { d.start(); }) == "device: no camera at /dev/video97");
  cameras::DeviceCamera byindex(context_for(cameras::DeviceCamera::params(), {{"device", std::string("96")}}));
  CHECK(message([&] { byindex.start(); }) == "device: no camera at /dev/video96");
  CHECK_THROWS_AS(
      cameras::DeviceCamera(context_for(cameras::DeviceCamera::params(), {{"device", std::string("webcam")}})),
      ConfigError);
  CHECK(cameras::device_index("/dev/video3") == 3);
  CHECK(cameras::device_index("12") == 12);
  CHECK(cameras::device_index("/dev/videoX") == -1);
}

TEST_CASE("every camera parameter is documented") {
  for (const auto& specs : {cameras::VideoCamera::params(), cameras::DeviceCamera::params()})
    for (const auto& p : specs) {
      INFO(p.name());
      CHECK(!p.doc().empty());
      if (p.default_value()) CHECK(p.check(*p.default_value()).empty());
    }
}

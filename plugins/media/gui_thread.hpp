// The one thread of the process that calls OpenCV HighGUI. Its Qt backend
// binds the application and every window to the thread that used it first:
// a window created, drawn or closed from another thread waits on that first
// thread's event loop, which the control loop never runs. So every window of
// this library (the --pick window and media.display's) lives on this thread,
// started on first use and stopped when the library is unloaded.
#pragma once

#include <condition_variable>
#include <deque>
#include <functional>
#include <future>
#include <mutex>
#include <thread>

namespace softservo::media {

// Work the GUI thread repeats while nothing else is asked of it: a display
// showing its newest picture and handling its window's events. pump() is
// expected to wait a few ms itself (cv::waitKey).
class GuiPump {
 public:
  virtual ~GuiPump() = default;
  virtual void pump() = 0;
};

class GuiThread {
 public:
  static GuiThread& instance();
  ~GuiThread();
  GuiThread(const GuiThread&) = delete;
  GuiThread& operator=(const GuiThread&) = delete;

  // Runs `task` on the GUI thread and waits for it; rethrows what it threw.
  void call(std::function<void()> task);
  // While set, the GUI thread runs pump->pump() between tasks; nullptr stops
  // it (returns once the pump is no longer running).
  void set_pump(GuiPump* pump);

 private:
  GuiThread();
  void main();

  std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<std::packaged_task<void()>> tasks_;
  GuiPump* pump_ = nullptr;
  bool quit_ = false;
  std::thread thread_;
};

}  // namespace softservo::media

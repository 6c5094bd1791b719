#include "gui_thread.hpp"

namespace softservo::media {

GuiThread& GuiThread::instance() {
  static GuiThread gui;
  return gui;
}

GuiThread::GuiThread() : thread_([this] { main(); }) {}

GuiThread::~GuiThread() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    quit_ = true;
  }
  wake_.notify_all();
  thread_.join();
}

void GuiThread::call(std::function<void()> task) {
  std::packaged_task<void()> job(std::move(task));
  std::future<void> done = job.get_future();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    tasks_.push_back(std::move(job));
  }
  wake_.notify_all();
  done.get();
}

void GuiThread::set_pump(GuiPump* pump) {
  // As a task: when it has run, the old pump is not running and never will again.
  call([this, pump] {
    std::lock_guard<std::mutex> lock(mutex_);
    pump_ = pump;
  });
}

void GuiThread::main() {
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    if (!tasks_.empty()) {
      std::packaged_task<void()> job = std::move(tasks_.front());
      tasks_.pop_front();
      lock.unlock();
      job();  // its exception goes to the caller's future
      lock.lock();
    } else if (quit_) {
      return;
    } else if (pump_) {
      GuiPump* pump = pump_;
      lock.unlock();
      pump->pump();
      lock.lock();
    } else {
      wake_.wait(lock);
    }
  }
}

}  // namespace softservo::media

#include "robot_support.hpp"

#include <chrono>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <thread>

namespace softservo::conformance::detail {

void RobotUnderTest::abandon() {
  (void)robot.release();
  (void)peer.release();
}

RobotUnderTest started(const ComponentInfo& info, const Params& p, const Options& opt, std::string& error, bool start) {
  RobotUnderTest out;
  try {
    if (!opt.peer.empty()) out.peer = Peer::start(opt.peer, opt.peer_ready_timeout);
  } catch (const std::exception& e) {
    error = e.what();
    return out;
  }
  auto ctx = make_context(info, p, 0, 0, opt.seed);
  if (out.peer) ctx.base_dir = out.peer->dir();
  out.robot = make_as<Robot>(info, ctx, error);
  if (!out.robot || !start) return out;
  try {
    out.robot->start();
  } catch (const std::exception& e) {
    error = std::string("start() failed: ") + e.what();
    if (opt.peer.empty()) error += "; a driver of a robot in another process is checked with --peer \"CMD ...\"";
    out.robot.reset();
  }
  return out;
}

struct WatchedCalls::State {
  std::mutex m;
  std::condition_variable cv;
  std::function<void()> job;
  std::exception_ptr thrown;
  bool pending = false, quit = false;
  std::thread worker;
  void loop() {
    std::unique_lock l(m);
    for (;;) {
      cv.wait(l, [&] { return (pending && job) || quit; });
      if (!job) return;
      auto fn = std::move(job);
      job = nullptr;
      l.unlock();
      std::exception_ptr e;
      try {
        fn();
      } catch (...) {
        e = std::current_exception();
      }
      l.lock();
      thrown = e;
      pending = false;
      cv.notify_all();
    }
  }
};

WatchedCalls::WatchedCalls() : s_(std::make_shared<State>()) {
  s_->worker = std::thread([s = s_] { s->loop(); });
}

WatchedCalls::~WatchedCalls() {
  {
    std::lock_guard l(s_->m);
    s_->quit = true;
    s_->cv.notify_all();
  }
  if (stuck())
    s_->worker.detach();  // blocked in plugin code: it goes with the process
  else
    s_->worker.join();
}

bool WatchedCalls::stuck() const {
  std::lock_guard l(s_->m);
  return s_->pending;
}

bool WatchedCalls::run(double seconds, const std::function<void()>& fn) {
  std::unique_lock l(s_->m);
  if (s_->pending) return false;
  s_->job = fn;
  s_->pending = true;
  s_->thrown = nullptr;
  s_->cv.notify_all();
  if (!s_->cv.wait_for(l, std::chrono::duration<double>(seconds), [&] { return !s_->pending; })) return false;
  if (s_->thrown) std::rethrow_exception(std::exchange(s_->thrown, nullptr));
  return true;
}

bool WatchedCalls::wait(double seconds) {
  std::unique_lock l(s_->m);
  return s_->cv.wait_for(l, std::chrono::duration<double>(seconds), [&] { return !s_->pending; });
}

double declared_timeout(const ComponentInfo& info, const Params& p, std::string& how) {
  for (const char* key : {"read_timeout", "timeout"})
    if (const ParamSpec* s = find_param(info, key); s && s->type() == ParamType::Double && p.find(key)) {
      if (const auto* v = std::get_if<double>(p.find(key))) {
        how = fmt::format("{} = {} s", key, num(*v));
        return *v;
      }
    }
  how = "1 s assumed: declares no read_timeout";
  return 1.0;
}

double follow_tolerance(const ComponentInfo& info) {
  for (const auto& t : info.traits)
    if (t.rfind("follow-tolerance=", 0) == 0) {
      try {
        const double f = std::stod(t.substr(17));
        if (f > 0) return f;
      } catch (const std::exception&) {
      }
    }
  return 0.2;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace softservo::conformance::detail

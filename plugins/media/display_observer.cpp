#include "display_observer.hpp"

#include "display_server.hpp"

#include <softservo/error.hpp>
#include <softservo/settings.hpp>

#include <opencv2/highgui.hpp>

namespace softservo::media {

namespace {

struct DisplaySettings {
  std::string title;
  static const SettingsSpec<DisplaySettings>& spec() {
    static const auto spec = [] {
      SettingsSpec<DisplaySettings> s;
      s.field("title", &DisplaySettings::title).def("softservo").doc("the window's title");
      return s;
    }();
    return spec;
  }
};

extern "C" void on_pick_mouse(int event, int x, int y, int, void* user) {
  auto* pending = static_cast<std::vector<PickEvent>*>(user);
  if (event == cv::EVENT_LBUTTONDOWN) pending->push_back({PickEvent::Kind::Click, cv::Point2d(x, y)});
  if (event == cv::EVENT_RBUTTONDOWN) pending->push_back({PickEvent::Kind::Undo, {}});
}

PickEvent key_event(int key) {
  switch (key & 0xff) {
    case 13:
    case 10:
    case ' ':
      return {PickEvent::Kind::Accept, {}};
    case 8:
    case 127:
      return {PickEvent::Kind::Undo, {}};
    case 27:
    case 'q':
      return {PickEvent::Kind::Cancel, {}};
    default:
      return {};
  }
}

}  // namespace

std::vector<ParamSpec> DisplayObserver::params() { return DisplaySettings::spec().params(); }

DisplayObserver::DisplayObserver(const Context& ctx) : title_(ctx.params.as<DisplaySettings>().title) {
  if (const std::string why = display_unreachable(); !why.empty())
    throw Error("media.display needs a graphical session (" + why +
                "); write a video (media.video, --video FILE) or snapshots (media.snapshot, --snapshot) instead");
}

DisplayObserver::~DisplayObserver() {
  try {
    stop_showing();
  } catch (...) {
    // A destructor never throws; the window goes with the process.
  }
}

void DisplayObserver::open_window() {
  if (open_) return;
  // GUI_NORMAL: no toolbar, and no context menu stealing the right click (Qt).
  cv::namedWindow(title_, cv::WINDOW_AUTOSIZE | cv::WINDOW_GUI_NORMAL);
  cv::setMouseCallback(title_, on_pick_mouse, &pending_);
  open_ = true;
}

void DisplayObserver::close_window() {
  if (!open_) return;
  cv::setMouseCallback(title_, nullptr, nullptr);
  cv::destroyWindow(title_);
  cv::waitKey(1);  // lets the toolkit actually close it
  open_ = false;
}

void DisplayObserver::stop_showing() {
  if (pumping_) {
    GuiThread::instance().set_pump(nullptr);
    pumping_ = false;
  }
  // Only a display that used the GUI thread has a window to close there.
  if (used_gui_) GuiThread::instance().call([this] { close_window(); });
  used_gui_ = false;
}

void DisplayObserver::on_start(const ObserverView& view) {
  {
    std::lock_guard<std::mutex> lock(mailbox_mutex_);
    if (view.overlay) view.overlay->copyTo(mailbox_);  // sizes the mailbox before the loop
    fresh_ = view.overlay != nullptr;
  }
  used_gui_ = true;
  GuiThread::instance().call([this] { open_window(); });
  GuiThread::instance().set_pump(this);
  pumping_ = true;
}

void DisplayObserver::on_cycle(const ObserverView& view) {
  if (!view.overlay) return;
  std::unique_lock<std::mutex> lock(mailbox_mutex_, std::try_to_lock);
  if (!lock.owns_lock()) return;  // the GUI thread is taking the last picture: skip this one
  view.overlay->copyTo(mailbox_);
  fresh_ = true;
}

void DisplayObserver::pump() {
  bool new_picture = false;
  {
    std::lock_guard<std::mutex> lock(mailbox_mutex_);
    if (fresh_) {
      // Copied, not swapped: the mailbox keeps its buffer, so the control
      // thread's next copy into it never allocates.
      mailbox_.copyTo(showing_);
      fresh_ = false;
      new_picture = true;
    }
  }
  if (new_picture) cv::imshow(title_, showing_);
  cv::waitKey(10);  // the window's events, and the pace of this pump
}

void DisplayObserver::on_finish(const ObserverView&) { stop_showing(); }

void DisplayObserver::show(const cv::Mat& image) {
  used_gui_ = true;
  GuiThread::instance().call([&] {
    open_window();
    cv::imshow(title_, image);
  });
}

PickEvent DisplayObserver::next_event() {
  PickEvent e;
  GuiThread::instance().call([&] {
    if (const PickEvent key = key_event(cv::waitKey(20)); key.kind != PickEvent::Kind::None) pending_.push_back(key);
    if (pending_.empty()) {
      if (cv::getWindowProperty(title_, cv::WND_PROP_VISIBLE) < 1) e = {PickEvent::Kind::Cancel, {}};
      return;
    }
    e = pending_.front();
    pending_.erase(pending_.begin());
  });
  return e;
}

}  // namespace softservo::media

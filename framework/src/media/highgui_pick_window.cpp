// The HighGUI window of `run --pick` (point_picker.hpp), in the media
// module: opencv_highgui (Qt) is never linked into the host.
#include "observe/overlay.hpp"
#include "observe/point_picker.hpp"
#include "softservo/error.hpp"

#include <opencv2/highgui.hpp>

namespace softservo::host {

namespace {
extern "C" void on_pick_mouse(int event, int x, int y, int, void* user) {
  auto* pending = static_cast<std::vector<PickEvent>*>(user);
  if (event == cv::EVENT_LBUTTONDOWN) pending->push_back({PickEvent::Kind::Click, cv::Point2d(x, y)});
  if (event == cv::EVENT_RBUTTONDOWN) pending->push_back({PickEvent::Kind::Undo, {}});
}
}  // namespace

HighGuiPickWindow::HighGuiPickWindow(std::string title) : title_(std::move(title)) {
  if (!has_graphical_session())
    throw Error(
        "--pick needs a graphical session (DISPLAY is not set); give the tracker `initial = [[u, v], ...]` "
        "or let it find the markers in the first frame");
  // GUI_NORMAL: no toolbar, and no context menu stealing the right click (Qt).
  cv::namedWindow(title_, cv::WINDOW_AUTOSIZE | cv::WINDOW_GUI_NORMAL);
  cv::setMouseCallback(title_, on_pick_mouse, &pending_);
}

HighGuiPickWindow::~HighGuiPickWindow() {
  cv::setMouseCallback(title_, nullptr, nullptr);
  cv::destroyWindow(title_);
  cv::waitKey(1);  // lets the GUI thread actually close it
}

void HighGuiPickWindow::show(const cv::Mat& image) { cv::imshow(title_, image); }

PickEvent HighGuiPickWindow::next_event() {
  const int key = cv::waitKey(20);
  switch (key & 0xff) {
    case 13:
    case 10:
    case ' ':
      pending_.push_back({PickEvent::Kind::Accept, {}});
      break;
    case 8:
    case 127:
      pending_.push_back({PickEvent::Kind::Undo, {}});
      break;
    case 27:
    case 'q':
      pending_.push_back({PickEvent::Kind::Cancel, {}});
      break;
    default:
      break;
  }
  if (pending_.empty() && cv::getWindowProperty(title_, cv::WND_PROP_VISIBLE) < 1) return {PickEvent::Kind::Cancel, {}};
  if (pending_.empty()) return {};
  const PickEvent e = pending_.front();
  pending_.erase(pending_.begin());
  return e;
}

}  // namespace softservo::host

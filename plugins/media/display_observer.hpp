// `media.display` (`run --display`): a live window of the host's overlay,
// and — as its second interface, softservo::PickWindow — the window `run
// --pick` clicks the tracker's initial points in before the run.
//
// Every HighGUI call runs on the library's GUI thread (gui_thread.hpp).
// on_cycle only copies a new overlay into a mailbox (newest wins; a cycle
// that finds the GUI thread copying the last one out skips, never waits: a
// window is for watching, so losing a picture is fine in either clock); the
// GUI thread shows it and handles the window's events between pictures.
#pragma once

#include "gui_thread.hpp"

#include <softservo/observer.hpp>
#include <softservo/pick_window.hpp>

#include <mutex>
#include <string>
#include <vector>

namespace softservo::media {

class DisplayObserver final : public Observer, public PickWindow, private GuiPump {
 public:
  static std::vector<ParamSpec> params();
  explicit DisplayObserver(const Context& ctx);
  ~DisplayObserver() override;

  // Observer
  bool wants_overlay() const override { return true; }
  void on_start(const ObserverView& view) override;
  void on_cycle(const ObserverView& view) override;
  void on_finish(const ObserverView& view) override;

  // PickWindow
  void show(const cv::Mat& image) override;
  PickEvent next_event() override;

 private:
  void pump() override;  // GUI thread: shows the newest picture, handles events
  void open_window();    // GUI thread
  void close_window();   // GUI thread
  void stop_showing();   // the pump off, the window closed

  std::string title_;
  bool open_ = false;      // GUI thread only
  bool used_gui_ = false;  // caller's thread: a window may be open on the GUI thread
  bool pumping_ = false;   // caller's thread: the pump is set
  std::mutex mailbox_mutex_;
  cv::Mat mailbox_;  // the newest overlay, written by the control thread
  bool fresh_ = false;
  cv::Mat showing_;                 // GUI thread: the picture on screen
  std::vector<PickEvent> pending_;  // GUI thread: clicks the mouse callback saw
};

}  // namespace softservo::media

// `media.snapshot` (`run --snapshot`): the host's overlay of the run's first
// and last moments as first.png and last.png. Both are written in on_start
// and on_finish, which may block briefly; on_cycle does nothing.
#pragma once

#include <softservo/observer.hpp>

#include <string>

namespace softservo::media {

class SnapshotObserver final : public Observer {
 public:
  static std::vector<ParamSpec> params();
  explicit SnapshotObserver(const Context& ctx);

  bool wants_overlay() const override { return true; }
  void on_start(const ObserverView& view) override { save(view, "first.png"); }
  void on_cycle(const ObserverView&) override {}
  void on_finish(const ObserverView& view) override { save(view, "last.png"); }

 private:
  void save(const ObserverView& view, const char* name) const;
  std::string dir_;
};

}  // namespace softservo::media

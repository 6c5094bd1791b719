#include "observe/component_observer.hpp"

#include <exception>
#include <iostream>

namespace softservo::host {

RunState run_state(Phase phase) {
  switch (phase) {
    case Phase::Explore:
      return RunState::Initialising;
    case Phase::Control:
      return RunState::Controlling;
    case Phase::Hold:
      return RunState::Holding;
  }
  return RunState::Controlling;
}

template <class Hook>
void ComponentObserver::guarded(const char* hook, Hook&& call) {
  if (disabled_) return;
  try {
    call();
  } catch (const std::exception& e) {
    const std::string what = e.what();
    std::cerr << "warning: " << name_ << " disabled: " << hook << " threw: " << what.substr(0, what.find('\n'))
              << "; the run goes on without it\n";
    disabled_ = true;
  } catch (...) {
    std::cerr << "warning: " << name_ << " disabled: " << hook << " threw a non-standard exception; the run goes on "
              << "without it\n";
    disabled_ = true;
  }
}

ComponentObserver::ComponentObserver(const ObserverSlot& slot, const PipelineConfig& cfg)
    : observer_(slot.observer), name_("[" + slot.table + "] (" + slot.plugin + ")") {
  guarded("wants_frame", [&] {
    wants_frame_ = observer_->wants_frame();
    if (observer_->wants_overlay()) overlay_ = std::make_unique<Overlay>(cfg);
  });
}

ObserverView ComponentObserver::translate(const View& v, RunState state, const cv::Mat* overlay) const {
  const CycleSignals& sig = v.signals;
  return ObserverView{v.t,    v.cycle, state, v.stop_reason, v.eta,          v.error, v.target,
                      v.u,    sig.x,   sig.A, sig.out.p,     sig.out.energy, v.s,     wants_frame_ ? v.frame : nullptr,
                      overlay};
}

const cv::Mat* ComponentObserver::overlay_for(const View& v) {
  if (!overlay_ || !clock_.due(v)) return nullptr;
  overlay_->draw(v, canvas_);
  return &canvas_;
}

void ComponentObserver::on_start(const View& v) {
  guarded("on_start", [&] { observer_->on_start(translate(v, RunState::Initialising, overlay_for(v))); });
}

void ComponentObserver::on_cycle(const View& v) {
  guarded("on_cycle", [&] { observer_->on_cycle(translate(v, run_state(v.signals.phase), overlay_for(v))); });
}

void ComponentObserver::on_finish(const View& v) {
  guarded("on_finish", [&] { observer_->on_finish(translate(v, RunState::Stopped, nullptr)); });
}

}  // namespace softservo::host

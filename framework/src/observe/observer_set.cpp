#include "observe/observer_set.hpp"
#include "util/messages.hpp"

#include <exception>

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

template <class Call>
void ObserverSet::guarded(Entry& e, const char* hook, Call&& call) {
  if (e.disabled) return;
  try {
    call();
  } catch (const std::exception& ex) {
    const std::string what = ex.what();
    print_warning(e.name + " disabled: " + hook + " threw: " + what.substr(0, what.find('\n')) +
                  "; the run goes on without it");
    e.disabled = true;
  } catch (...) {
    print_warning(e.name + " disabled: " + hook + " threw a non-standard exception; the run goes on without it");
    e.disabled = true;
  }
}

ObserverSet::ObserverSet(const Pipeline& p, const PipelineConfig& cfg) : target_(p.target), zero_(Vector::Zero(p.n)) {
  bool overlay = false;
  for (const auto& slot : p.observers) {
    Entry e{slot.observer, "[" + slot.table + "] (" + slot.plugin + ")"};
    guarded(e, "wants_frame", [&] {
      e.wants_frame = e.observer->wants_frame();
      e.wants_overlay = e.observer->wants_overlay();
    });
    overlay = overlay || (!e.disabled && e.wants_overlay);
    reads_frame_ = reads_frame_ || (!e.disabled && (e.wants_frame || e.wants_overlay));
    entries_.push_back(std::move(e));
  }
  if (overlay) overlay_.emplace(cfg, p);
}

const cv::Mat* ObserverSet::draw_overlay(const CycleSignals& sig, const Frame* frame) {
  if (!overlay_) return nullptr;
  bool wanted = false;
  for (const auto& e : entries_) wanted = wanted || (!e.disabled && e.wants_overlay);
  if (!wanted) return nullptr;
  overlay_->draw(frame, sig.s, sig.err, sig.t, canvas_);
  return &canvas_;
}

void ObserverSet::call_all(Hook hook, const char* hook_name, const CycleSignals& sig, long cycle, RunState state,
                           const char* stop_reason, VectorCRef u, const Frame* frame, const cv::Mat* overlay) {
  for (auto& e : entries_)
    guarded(e, hook_name, [&] {
      const ObserverView view{sig.t,
                              cycle,
                              state,
                              stop_reason,
                              sig.eta,
                              sig.err,
                              target_,
                              u,
                              sig.x,
                              sig.A,
                              sig.out.p,
                              sig.out.energy,
                              sig.s,
                              e.wants_frame ? frame : nullptr,
                              e.wants_overlay ? overlay : nullptr};
      ((*e.observer).*hook)(view);
    });
}

void ObserverSet::start(const CycleSignals& sig, const Frame* frame) {
  // The first picture, on the clock's grid: the first cycle draws again only for a new frame.
  const cv::Mat* overlay = overlay_ && clock_.due(frame, sig.t) ? draw_overlay(sig, frame) : nullptr;
  call_all(&Observer::on_start, "on_start", sig, -1, RunState::Initialising, "", zero_, frame, overlay);
}

void ObserverSet::cycle(const CycleSignals& sig, const Frame* frame) {
  if (entries_.empty()) return;
  const cv::Mat* overlay = overlay_ && clock_.due(frame, sig.t) ? draw_overlay(sig, frame) : nullptr;
  call_all(&Observer::on_cycle, "on_cycle", sig, static_cast<long>(sig.n), run_state(sig.phase), "", sig.u_sent, frame,
           overlay);
}

void ObserverSet::finish(const CycleSignals& sig, const Frame* frame, const std::string& stop_reason) {
  call_all(&Observer::on_finish, "on_finish", sig, static_cast<long>(sig.n), RunState::Stopped, stop_reason.c_str(),
           zero_, frame, draw_overlay(sig, frame));
}

}  // namespace softservo::host

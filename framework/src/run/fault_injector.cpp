#include "run/fault_injector.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstring>

namespace softservo::host {

namespace {

// The components of a pipeline that can make faults themselves, in the order
// they are asked: the kinds table's, so the world first (it owns the scene).
std::vector<std::pair<std::string, FaultTarget*>> targets_of(Pipeline& p) {
  std::vector<std::pair<std::string, FaultTarget*>> out;
  for (const auto& c : p.components())
    if (auto* t = dynamic_cast<FaultTarget*>(c.component)) out.emplace_back(c.table, t);
  return out;
}

std::string where(const FaultSpec& f) { return f.where.str() + ": [[faults]] " + f.type; }

}  // namespace

void FaultInjector::configure(const std::vector<FaultSpec>& faults, Pipeline& p, int k) {
  faults_.clear();
  hide_now_.assign(static_cast<std::size_t>(k), 0);
  const auto targets = targets_of(p);
  auto find_target = [&](const std::string& name) -> FaultTarget* {
    for (auto& [n, t] : targets)
      if (t->supports_fault(name.c_str())) return t;
    return nullptr;
  };
  for (const auto& f : faults) {
    Active a;
    a.spec = f;
    if (f.type == "hide_marker") {
      for (int i : f.points)
        if (i >= k) throw Error(fmt::format("{}: point {} does not exist (the tracker has {} points)", where(f), i, k));
    } else if (f.type == "camera_roll") {
      a.target = find_target("camera_roll");
      if (!a.target && f.center.empty()) {
        if (!p.camera)
          throw Error(where(f) +
                      ": give center = [u, v], the pixel the image turns about (this pipeline has no camera)");
        a.spec.center = {0.5 * (p.camera->width() - 1), 0.5 * (p.camera->height() - 1)};
      }
    } else if (f.type == "stiffness") {
      a.target = find_target("stiffness");
      if (!a.target)
        throw Error(where(f) +
                    ": no component of this pipeline can change its stiffness (needs a [world] that supports it)");
    } else if (f.type == "kill_robot_server") {
      if (f.robot >= static_cast<int>(p.robots.size()))
        throw Error(fmt::format("{}: robot {} does not exist ({} robots)", where(f), f.robot, p.robots.size()));
      a.target = dynamic_cast<FaultTarget*>(p.robots[static_cast<std::size_t>(f.robot)].robot.get());
      if (!a.target || !a.target->supports_fault("kill_robot_server"))
        throw Error(fmt::format("{}: robots[{}] ({}) has no server it can kill", where(f), f.robot,
                                p.robots[static_cast<std::size_t>(f.robot)].table));
    }
    faults_.push_back(std::move(a));
  }
}

bool FaultInjector::begin_cycle(double t, std::string& why) {
  drop_now_ = false;
  nan_now_ = nullptr;
  std::fill(hide_now_.begin(), hide_now_.end(), 0);
  for (auto& a : faults_) {
    const FaultSpec& f = a.spec;
    if (!a.started) {
      if (t + 1e-12 < f.at) continue;
      a.started = true;
      a.remaining = f.cycles;
      ++fired_;
      if (a.target) {
        const double value = f.type == "stiffness" || f.type == "camera_roll" ? f.value : 0.0;
        if (!a.target->inject_fault(f.type.c_str(), value)) {
          why = fmt::format("fault injection: {} could not be made", f.type);
          return false;
        }
        continue;
      }
      if (f.type == "camera_roll") {
        // Steps compose: a second roll fault turns further.
        const double r = f.value * M_PI / 180.0;
        Eigen::Matrix2d R;
        R << std::cos(r), -std::sin(r), std::sin(r), std::cos(r);
        roll_ = R * roll_;
        center_ << f.center[0], f.center[1];
        roll_active_ = true;
      } else if (f.type == "nan") {
        nan_now_ = f.signal.c_str();
      }
    }
    if (a.target || a.remaining == 0) continue;
    if (f.type == "hide_marker") {
      for (int i : f.points) hide_now_[static_cast<std::size_t>(i)] = 1;
    } else if (f.type == "drop_frames") {
      drop_now_ = true;
    } else {
      continue;
    }
    if (a.remaining > 0) --a.remaining;
  }
  return true;
}

void FaultInjector::apply_to_points(PointSet& s) const {
  if (roll_active_)
    for (int i = 0; i < s.size(); ++i) s.uv.segment<2>(2 * i) = center_ + roll_ * (s.uv.segment<2>(2 * i) - center_);
  for (std::size_t i = 0; i < hide_now_.size() && i < s.valid.size(); ++i)
    if (hide_now_[i]) s.valid[i] = 0;
  if (nan_now_ && std::strcmp(nan_now_, "s") == 0)
    for (int i = 0; i < s.size(); ++i)
      if (s.valid[static_cast<std::size_t>(i)]) {
        s.uv(2 * i) = std::nan("");
        break;
      }
}

void FaultInjector::apply(const char* signal, VectorRef v) const {
  if (nan_now_ && std::strcmp(nan_now_, signal) == 0 && v.size() > 0) v(0) = std::nan("");
}

void FaultInjector::apply_to_jacobian(MatrixRef A) const {
  if (nan_now_ && std::strcmp(nan_now_, "A") == 0 && A.size() > 0) A(0, 0) = std::nan("");
}

void FaultInjector::at(Probe probe, CycleSignals& sig) const {
  switch (probe) {
    case Probe::Measured:
      apply("x", sig.x);
      if (sig.fresh) apply_to_points(sig.s);
      return;
    case Probe::Featured:
      apply("eta", sig.eta);
      return;
    case Probe::Estimated:
      apply_to_jacobian(sig.A);
      return;
    case Probe::Controlled:
      apply("u", sig.out.u);
      return;
  }
}

}  // namespace softservo::host

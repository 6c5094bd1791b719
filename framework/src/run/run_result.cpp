#include "run/run_result.hpp"

#include "run/summary_json.hpp"
#include "softservo/error.hpp"
#include "util/checked_file.hpp"
#include "util/unit_format.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <cmath>

namespace softservo::host {

namespace {
// JSON has no NaN/Inf: they become null rather than an unparseable file.
nlohmann::json number(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr); }
nlohmann::json stats(const TimingStats& s) {
  return {{"median", number(s.median)}, {"p99", number(s.p99)}, {"max", number(s.max)}};
}
}  // namespace

std::string summary_json(const RunResult& r) {
  nlohmann::json j;
  j["task"] = r.task;
  j["m"] = r.m;
  j["n"] = r.n;
  j["converged"] = r.converged;
  j["stop_reason"] = r.stop.text();
  j["time_s"] = number(r.time_s);
  j["converge_time_s"] = r.converge_time_s ? number(*r.converge_time_s) : nlohmann::json(nullptr);
  j["final_error"] = nlohmann::json::array();
  for (Eigen::Index i = 0; i < r.final_error.size(); ++i) j["final_error"].push_back(number(r.final_error(i)));
  j["final_error_norm"] = number(r.final_error_norm);
  j["cycles"] = r.cycles;
  j["wall_time_s"] = number(r.wall_time_s);
  j["cycle_time_us"] = stats(r.cycle_time_us);
  j["jitter_us"] = stats(r.jitter_us);
  j["deadline_misses"] = r.deadline_misses;
  j["overruns"] = r.overruns;
  j["faults_injected"] = r.faults_injected;
  j["init_time_s"] = number(r.init_time_s);
  j["progress"] = {{"actions", nlohmann::json::array()}, {"gain_scale", number(r.progress_gain_scale)}};
  for (const auto& a : r.progress_actions)
    j["progress"]["actions"].push_back({{"t", number(a.t)}, {"action", a.action}});
  if (r.noise) {
    j["noise"] = nlohmann::json::array();
    for (Eigen::Index i = 0; i < r.noise->size(); ++i) j["noise"].push_back(number((*r.noise)(i)));
  } else {
    j["noise"] = nullptr;
  }
  j["noise_window_s"] = number(r.noise_window_s);
  j["clock"] = r.clock;
  j["robots_stopped"] = r.robots_stopped;
  j["eta_features"] = r.units.eta_features;
  j["eta_units"] = r.units.eta_units;
  j["x_units"] = r.units.x_units;
  const RealtimeApplied& rt = r.realtime;
  j["realtime"] = {
      {"priority", rt.priority},
      {"cpu", rt.cpu},
      {"memory_locked", rt.memory_locked},
      {"timer_slack_ns", rt.timer_slack_ns >= 0 ? nlohmann::json(rt.timer_slack_ns) : nlohmann::json(nullptr)},
      {"spin_us", rt.spin_us},
      {"acquisition_thread", rt.acquisition_thread}};
  return j.dump(2) + "\n";
}

void write_summary(const std::string& path, const RunResult& r) { write_whole_file(path, summary_json(r)); }

std::string describe(const RunResult& r) {
  // Each coordinate at its unit's precision, grouped by unit ("[-0.55 0.69] px  [-0.0003] rad").
  const std::vector<double> e(r.final_error.data(), r.final_error.data() + r.final_error.size());
  const std::string err = format_grouped(e, r.units.eta_units, 64);
  return fmt::format(
      "{}: {} after {:.3f} s ({} cycles, {:.2f} s wall, {:.0f}x real time); final error {} (norm {:.3g}){}", r.task,
      r.stop.text(), r.time_s, r.cycles, r.wall_time_s, r.wall_time_s > 0 ? r.time_s / r.wall_time_s : 0.0, err,
      r.final_error_norm, r.converge_time_s ? fmt::format("; reached tolerance at {:.3f} s", *r.converge_time_s) : "");
}

std::string noise_warning(const RunResult& r, const Vector& tolerance) {
  if (!r.noise) return {};
  std::string which;
  for (Eigen::Index i = 0; i < r.noise->size() && i < tolerance.size(); ++i) {
    if ((*r.noise)(i) <= tolerance(i)) continue;
    const std::string unit = static_cast<std::size_t>(i) < r.units.eta_units.size()
                                 ? r.units.eta_units[static_cast<std::size_t>(i)]
                                 : std::string();
    which += fmt::format("{}η[{}] noise σ {} > tolerance {} {}", which.empty() ? "" : ", ", i,
                         format_in_unit((*r.noise)(i), unit), format_in_unit(tolerance(i), unit), unit_text(unit));
  }
  if (which.empty()) return {};
  return fmt::format(
      "warning: {} (over the last {:.3g} s); convergence is judged on the window mean, "
      "a tolerance above the noise is more telling",
      which, r.noise_window_s);
}

}  // namespace softservo::host

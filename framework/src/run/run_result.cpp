#include "run/run_result.hpp"

#include "softservo/error.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>

namespace softservo::host {

namespace {
// JSON has no NaN/Inf: they become null rather than an unparseable file.
nlohmann::json number(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr); }
nlohmann::json stats(const TimingStats& s) {
  return {{"median", number(s.median)}, {"p99", number(s.p99)}, {"max", number(s.max)}};
}
}  // namespace

void write_summary(const std::string& path, const RunResult& r) {
  nlohmann::json j;
  j["task"] = r.task;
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
  j["clock"] = r.clock;
  j["robots_stopped"] = r.robots_stopped;
  std::ofstream out(path);
  if (!out) throw Error("cannot write " + path);
  out << j.dump(2) << "\n";
}

std::string describe(const RunResult& r) {
  std::string err = "[";
  for (Eigen::Index i = 0; i < r.final_error.size(); ++i) err += fmt::format("{}{:.3g}", i ? ", " : "", r.final_error(i));
  err += "]";
  return fmt::format("{}: {} after {:.3f} s ({} cycles, {:.2f} s wall, {:.0f}x real time); final error {} (norm {:.3g}){}",
                     r.task, r.stop.text(), r.time_s, r.cycles, r.wall_time_s,
                     r.wall_time_s > 0 ? r.time_s / r.wall_time_s : 0.0, err, r.final_error_norm,
                     r.converge_time_s ? fmt::format("; reached tolerance at {:.3f} s", *r.converge_time_s) : "");
}

}  // namespace softservo::host

// softservo/host.hpp: the host as a library. Loading goes through the same
// steps as `softservo validate` (cli/load.hpp), running through the one run
// entry point (api/run_core.hpp).
#include "softservo/host.hpp"

#include "api/api_errors.hpp"
#include "api/describe.hpp"
#include "api/run_core.hpp"
#include "cli/load.hpp"
#include "run/pipeline.hpp"
#include "run/summary_json.hpp"

namespace softservo {

using host::translating_errors;

PipelineError::PipelineError(std::string file, int line, int column, std::string message)
    : Error(host::SourceLoc{file, line, column}.str() + ": " + message),
      file_(std::move(file)),
      line_(line),
      column_(column),
      message_(std::move(message)) {}

const char* to_string(StopReason r) {
  switch (r) {
    case StopReason::Converged:
      return "converged";
    case StopReason::Timeout:
      return "timeout";
    case StopReason::Interrupted:
      return "interrupted";
    case StopReason::Fault:
      return "fault";
  }
  return "fault";
}

int Record::find(const std::string& name) const {
  for (std::size_t c = 0; c < columns.size(); ++c)
    if (columns[c].name == name) return static_cast<int>(c);
  return -1;
}

std::vector<double> Record::column(const std::string& name) const {
  const int c = find(name);
  if (c < 0) throw Error("the run's record has no column '" + name + "'");
  std::vector<double> out(rows());
  for (std::size_t r = 0; r < out.size(); ++r) out[r] = values[r * columns.size() + static_cast<std::size_t>(c)];
  return out;
}

// ---- Pipeline ----

struct Pipeline::Impl {
  std::string path;
  host::LoadedPipeline loaded;
};

Pipeline::Pipeline(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Pipeline::Pipeline(Pipeline&&) noexcept = default;
Pipeline& Pipeline::operator=(Pipeline&&) noexcept = default;
Pipeline::~Pipeline() = default;

const std::string& Pipeline::path() const { return impl_->path; }
const std::string& Pipeline::task_name() const { return impl_->loaded.config.task.name; }
const std::string& Pipeline::resolved_toml() const { return impl_->loaded.config.resolved_toml; }
const std::vector<std::string>& Pipeline::warnings() const { return impl_->loaded.config.warnings; }

Validation Pipeline::validate() const {
  return translating_errors([&] {
    const auto& cfg = impl_->loaded.config;
    const auto built = host::Pipeline::build(cfg, *impl_->loaded.registry);
    Validation v;
    v.m = built.m;
    v.n = built.n;
    v.feature_blocks = static_cast<int>(built.features.size());
    v.robots = static_cast<int>(built.robots.size());
    if (const int k = built.tracker->point_count(); k >= 0) {
      built.check_points(cfg, k);
      v.points = k;
    }
    return v;
  });
}

namespace {

StopReason public_reason(host::StopKind k) {
  switch (k) {
    case host::StopKind::Converged:
      return StopReason::Converged;
    case host::StopKind::Interrupted:
      return StopReason::Interrupted;
    case host::StopKind::Timeout:
      return StopReason::Timeout;
    case host::StopKind::None:
    case host::StopKind::Fault:
      break;
  }
  return StopReason::Fault;
}

RunResult public_result(host::RunOutcome&& o, const host::PipelineConfig& cfg, const std::string& out_dir) {
  const host::RunResult& r = o.result;
  RunResult p;
  p.task = r.task;
  p.converged = r.converged;
  p.stop = public_reason(r.stop.kind);
  p.stop_message = r.stop.text();
  p.time_s = r.time_s;
  p.converge_time_s = r.converge_time_s;
  p.init_time_s = r.init_time_s;
  p.wall_time_s = r.wall_time_s;
  p.cycles = r.cycles;
  p.final_error.assign(r.final_error.data(), r.final_error.data() + r.final_error.size());
  p.final_error_norm = r.final_error_norm;
  p.summary_json = host::summary_json(r);
  p.config_toml = cfg.resolved_toml;
  p.record = std::move(o.record);
  p.out_dir = out_dir;
  p.output_error = r.output_error;
  return p;
}

}  // namespace

RunResult Pipeline::run(const RunSettings& settings) const {
  return translating_errors([&] {
    host::RunRequest req;
    req.out_dir = settings.out_dir;
    req.force = settings.force;
    req.clock = settings.clock == RunClock::Wall ? host::Clock::Wall : host::Clock::Virtual;
    req.quiet = settings.quiet;
    req.record = settings.record;
    req.interrupt = settings.stop;
    return public_result(host::run_resolved(impl_->loaded.config, *impl_->loaded.registry, req), impl_->loaded.config,
                         settings.out_dir);
  });
}

// ---- Host ----

struct Host::Impl {
  host::CommonOptions common;
  mutable std::unique_ptr<host::Registry> listing;  // every library, for plugins() and inspect()
  const host::Registry& registry() const {
    if (!listing) listing = host::load_registry(common, {}, false);
    return *listing;
  }
};

Host::Host(HostOptions options) : impl_(std::make_unique<Impl>()) {
  impl_->common.plugin_paths = std::move(options.plugin_paths);
}
Host::Host(Host&&) noexcept = default;
Host& Host::operator=(Host&&) noexcept = default;
Host::~Host() = default;

Pipeline Host::load(const std::string& path, const std::vector<std::string>& overrides) const {
  return translating_errors([&] {
    auto impl = std::make_unique<Pipeline::Impl>();
    impl->path = path;
    impl->loaded = host::load_pipeline(impl_->common, path, overrides, /*print_warnings=*/false);
    return Pipeline(std::move(impl));
  });
}

std::vector<ComponentDescription> Host::plugins() const { return host::describe_components(impl_->registry()); }

ComponentDescription Host::inspect(const std::string& name) const {
  if (auto table = host::describe_host_table(name)) return *table;
  return host::describe_component(impl_->registry().get(name));
}

std::vector<std::string> Host::warnings() const {
  std::vector<std::string> out;
  for (const auto& f : impl_->registry().failures()) out.push_back("skipped " + f.message());
  return out;
}

}  // namespace softservo

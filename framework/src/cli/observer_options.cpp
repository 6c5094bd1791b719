#include "cli/observer_options.hpp"

#include "config/source_location.hpp"
#include "observe/overlay.hpp"
#include "softservo/error.hpp"
#include "sweep/toml_text.hpp"
#include "util/output_dir.hpp"

#include <filesystem>
#include <system_error>
#include <variant>

namespace softservo::host {

namespace {

// A text parameter of a media observer as the host resolved it ("" when
// absent): the host reads it without the components' settings structs.
std::string text_param(const Params& p, const char* key) {
  const Value* v = p.find(key);
  const auto* text = v ? std::get_if<std::string>(v) : nullptr;
  return text ? *text : std::string();
}

namespace fs = std::filesystem;

std::string quoted(const std::string& text) { return toml_text(toml::value<std::string>(text)); }

std::string absolute(const std::string& path) { return fs::absolute(path).lexically_normal().string(); }

// Where a media observer writes a relative path: into the run's output
// directory (plugins/media/output_path.hpp has the same rule).
std::string output_path(const std::string& out_dir, const std::string& path) {
  const fs::path p(path);
  return (p.is_absolute() || out_dir.empty() ? p : fs::path(out_dir) / p).lexically_normal().string();
}

}  // namespace

void append_observer_options(ConfigDocument& doc, const RunCommandOptions& opt) {
  if (opt.display && !has_graphical_session())
    throw Error("--display needs a graphical session (DISPLAY is not set); use --video FILE or --snapshot instead");
  if (!opt.video.empty())
    doc.append_table("observers", {"plugin=\"media.video\"", "path=" + quoted(absolute(opt.video))},
                     "--video " + opt.video);
  if (opt.snapshot) doc.append_table("observers", {"plugin=\"media.snapshot\""}, "--snapshot");
  if (!opt.record.empty())
    doc.append_table("observers", {"plugin=\"media.record\"", "dir=" + quoted(absolute(opt.record))},
                     "--record " + opt.record);
  if (opt.display) doc.append_table("observers", {"plugin=\"media.display\""}, "--display");
}

void prepare_observer_outputs(const PipelineConfig& cfg, const std::string& out_dir, bool force) {
  for (const auto& o : cfg.observers) {
    if (o.plugin == "media.record") {
      prepare_output_dir(output_path(out_dir, text_param(o.params, "dir")), recording_layout(), force);
    } else if (o.plugin == "media.video") {
      const std::string path = output_path(out_dir, text_param(o.params, "path"));
      const fs::path parent = fs::path(path).parent_path();
      std::error_code ec;
      if (!parent.empty()) fs::create_directories(parent, ec);
      if (ec)
        throw LocatedError(o.locate("path"), "[" + o.table + "] (media.video) path: cannot create " + parent.string() +
                                                 ": " + ec.message());
    }
  }
}

std::vector<std::string> observer_files_in(const PipelineConfig& cfg, const std::string& out_dir) {
  std::vector<std::string> files;
  const auto in_run_dir = [&](const std::string& dir, const char* name) {
    return (fs::path(output_path(out_dir, dir)) / name).lexically_normal() ==
           (fs::path(out_dir) / name).lexically_normal();
  };
  for (const auto& o : cfg.observers)
    if (o.plugin == "media.snapshot" && in_run_dir(text_param(o.params, "dir"), "first.png"))
      files.insert(files.end(), {"first.png", "last.png"});
  return files;
}

}  // namespace softservo::host

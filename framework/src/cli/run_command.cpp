// `softservo run CONFIG`: build the pipeline, run it, write the outputs.
#include "cli/commands.hpp"
#include "cli/load.hpp"
#include "cli/observer_options.hpp"
#include "cli/pick_initial_points.hpp"
#include "cli/stop_signals.hpp"
#include "run/loop.hpp"
#include "util/checked_file.hpp"
#include "util/messages.hpp"
#include "util/output_dir.hpp"

#include "softservo/log_router.hpp"

#include <iostream>
#include <optional>

namespace softservo::host {

namespace {

// The pipeline file with the overrides and the tables the observer options
// stand for (cli/observer_options.hpp), resolved.
LoadedPipeline load_run_pipeline(const CommonOptions& common, const RunCommandOptions& opt,
                                 const std::vector<std::string>& overrides, bool print_warnings = true) {
  return load_pipeline(common, opt.config, overrides, print_warnings,
                       [&](ConfigDocument& doc) { append_observer_options(doc, opt); });
}

RunOptions run_options(const RunCommandOptions& opt, const PipelineConfig& cfg) {
  RunOptions ro;
  ro.out_dir = opt.out_dir.empty() ? "runs/" + cfg.task.name : opt.out_dir;
  ro.clock = opt.clock == "wall" ? Clock::Wall : Clock::Virtual;
  ro.interrupt = &stop_signal_received();
  ro.quiet = opt.quiet;
  return ro;
}

// --pick: the points clicked on the first frame become the tracker's
// initial points, and the pipeline is built afresh with them, as if they
// were in the file. False when the user cancelled.
bool pick_and_rebuild(const CommonOptions& common, const RunCommandOptions& opt, LoadedPipeline& loaded,
                      Pipeline& pipeline, const RunOptions& ro) {
  const std::optional<std::string> picked =
      pick_initial_points(loaded.config, pipeline, *open_pick_window(*loaded.registry));
  if (!picked) return false;
  std::cout << "picked: --set '" << *picked << "'\n";
  auto overrides = opt.overrides;
  overrides.push_back(*picked);
  pipeline = Pipeline{};
  loaded = load_run_pipeline(common, opt, overrides, /*print_warnings=*/false);
  pipeline = Pipeline::build(loaded.config, *loaded.registry, BuildPurpose::Run, run_context(ro));
  return true;
}

// Every file the run wrote into its directory (--video and --record name their own paths).
void print_outputs(const RunCommandOptions& opt, const PipelineConfig& cfg, const std::string& out_dir) {
  std::string files = "config.toml,log.csv,summary.json";
  for (const auto& f : observer_files_in(cfg, out_dir)) files += "," + f;
  std::cout << "outputs: " << out_dir << "/{" << files << "}\n";
  if (!opt.video.empty()) std::cout << "video: " << opt.video << "\n";
  if (!opt.record.empty()) std::cout << "recording: " << opt.record << "\n";
}

}  // namespace

int run_command(const CommonOptions& common, const RunCommandOptions& opt) {
  // main() has installed them already; again here for a caller that is not
  // main. A signal during set-up ends the run at its first cycle, with
  // complete outputs and stop_reason "interrupted".
  install_stop_signal_handlers();
  LoadedPipeline loaded;
  Pipeline pipeline;
  RunOptions ro;
  try {
    loaded = load_run_pipeline(common, opt, opt.overrides);
    ro = run_options(opt, loaded.config);
    // Every component is built (a media.video checks its file name) before
    // any earlier output is touched: a bad configuration costs nothing.
    pipeline = Pipeline::build(loaded.config, *loaded.registry, BuildPurpose::Run, run_context(ro));
    if (opt.pick && !pick_and_rebuild(common, opt, loaded, pipeline, ro)) {
      print_error("--pick cancelled; nothing was commanded");
      return kExitUsage;
    }
    // The recordings before --out: one may lie inside it, which then sees it empty.
    prepare_observer_outputs(loaded.config, ro.out_dir, opt.force);
    prepare_output_dir(ro.out_dir, run_layout(), opt.force);
  } catch (const std::exception& e) {
    print_error(e.what());
    return kExitUsage;
  }
  // What the components said while they were made, before anything the run prints.
  logging::drain();
  RunResult result;
  try {
    result = run_pipeline(pipeline, loaded.config, ro);
  } catch (const OutputError& e) {  // config.toml: before anything started
    print_error(std::string(e.what()) + "; nothing was commanded");
    return kExitNotConverged;
  } catch (const std::exception& e) {
    print_error(e.what());
    return kExitUsage;
  }
  if (!result.output_error.empty()) {
    // Never "converged" with a cut log or an empty summary: one error line,
    // what the run itself did after it, exit 1.
    print_error(result.output_error + "; the run's outputs in " + ro.out_dir +
                " are incomplete\nthe run: " + describe(result));
    return kExitNotConverged;
  }
  std::cout << describe(result) << "\n";
  if (!opt.quiet) print_outputs(opt, loaded.config, ro.out_dir);
  return result.converged ? kExitOk : kExitNotConverged;
}

}  // namespace softservo::host

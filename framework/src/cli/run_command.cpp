// `softservo run CONFIG`: build the pipeline, run it, write the outputs.
#include "cli/commands.hpp"
#include "cli/load.hpp"
#include "cli/media.hpp"
#include "cli/pick_initial_points.hpp"
#include "cli/stop_signals.hpp"
#include "run/loop.hpp"
#include "util/checked_file.hpp"
#include "util/messages.hpp"
#include "util/output_dir.hpp"

#include "softservo/log_router.hpp"

#include <atomic>
#include <csignal>
#include <iostream>
#include <memory>
#include <optional>

namespace softservo::host {

int run_command(const CommonOptions& common, const RunCommandOptions& opt) {
  // main() has installed them already; again here for a caller that is not
  // main. A signal during set-up ends the run at its first cycle, with
  // complete outputs and stop_reason "interrupted".
  install_stop_signal_handlers();
  LoadedPipeline loaded;
  Pipeline pipeline;
  try {
    loaded = load_pipeline(common, opt.config, opt.overrides);
    pipeline = Pipeline::build(loaded.config, *loaded.registry);
    if (opt.pick) {
      const std::optional<std::string> picked = media::pick_initial_points_in_window(loaded.config, pipeline);
      if (!picked) {
        print_error("--pick cancelled; nothing was commanded");
        return kExitUsage;
      }
      // A fresh pipeline with the picked points, as if they were in the file.
      std::cout << "picked: --set '" << *picked << "'\n";
      auto overrides = opt.overrides;
      overrides.push_back(*picked);
      pipeline = Pipeline{};
      loaded = load_pipeline(common, opt.config, overrides, /*print_warnings=*/false);
      pipeline = Pipeline::build(loaded.config, *loaded.registry);
    }
  } catch (const std::exception& e) {
    print_error(e.what());
    return kExitUsage;
  }
  // What the components said while they were made, before anything the run prints.
  logging::drain();
  RunOptions ro;
  ro.out_dir = opt.out_dir.empty() ? "runs/" + loaded.config.task.name : opt.out_dir;
  ro.clock = opt.clock == "wall" ? Clock::Wall : Clock::Virtual;
  ro.interrupt = &stop_signal_received();
  ro.quiet = opt.quiet;
  std::vector<std::unique_ptr<CycleObserver>> observers;
  RunResult result;
  try {
    // --video checks its file name first: a bad one must not cost an earlier run.
    if (!opt.video.empty()) observers.push_back(media::video_observer(loaded.config, opt.video));
    // The recording before --out: it may lie inside it, which then sees it empty.
    if (!opt.record.empty()) prepare_output_dir(opt.record, recording_layout(), opt.force);
    prepare_output_dir(ro.out_dir, run_layout(), opt.force);
    if (opt.snapshot) observers.push_back(media::snapshot_observer(loaded.config, ro.out_dir));
    if (!opt.record.empty()) observers.push_back(media::record_observer(opt.record));
    if (opt.display) observers.push_back(media::display_observer(loaded.config));
    for (auto& o : observers) ro.observers.push_back(o.get());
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
  if (!opt.quiet) {
    // Every file the run wrote into its directory (--video and --record name their own paths).
    std::string files = "config.toml,log.csv,summary.json";
    if (opt.snapshot) files += ",first.png,last.png";
    std::cout << "outputs: " << ro.out_dir << "/{" << files << "}\n";
    if (!opt.video.empty()) std::cout << "video: " << opt.video << "\n";
    if (!opt.record.empty()) std::cout << "recording: " << opt.record << "\n";
  }
  return result.converged ? kExitOk : kExitNotConverged;
}

}  // namespace softservo::host

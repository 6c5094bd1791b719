// `softservo run CONFIG`: build the pipeline, run it, write the outputs.
#include "cli/commands.hpp"
#include "cli/load.hpp"
#include "cli/pick_initial_points.hpp"
#include "observe/observers.hpp"
#include "run/loop.hpp"
#include "util/checked_file.hpp"
#include "util/output_dir.hpp"

#include <softservo/interrupt.hpp>

#include <atomic>
#include <csignal>
#include <iostream>
#include <memory>
#include <optional>

namespace softservo::host {

namespace {

std::atomic<bool> g_interrupted{false};
// Also the SDK's request, which a driver's start() polls while it connects.
extern "C" void on_signal(int) {
  g_interrupted.store(true);
  softservo::request_stop();
}

}  // namespace

int run_command(const CommonOptions& common, const RunCommandOptions& opt) {
  // First thing: a signal during set-up must not kill the process before it
  // can write its outputs; the loop checks the flag every cycle.
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  LoadedPipeline loaded;
  Pipeline pipeline;
  try {
    loaded = load_pipeline(common, opt.config, opt.overrides);
    pipeline = Pipeline::build(loaded.config, *loaded.registry);
    if (opt.pick) {
      std::optional<std::string> picked;
      {
        HighGuiPickWindow window;
        picked = pick_initial_points(loaded.config, pipeline, window);
      }
      if (!picked) {
        std::cerr << "error: --pick cancelled; nothing was commanded\n";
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
    std::cerr << "error: " << e.what() << "\n";
    return kExitUsage;
  }
  RunOptions ro;
  ro.out_dir = opt.out_dir.empty() ? "runs/" + loaded.config.task.name : opt.out_dir;
  ro.clock = opt.clock == "wall" ? Clock::Wall : Clock::Virtual;
  ro.interrupt = &g_interrupted;
  ro.quiet = opt.quiet;
  std::vector<std::unique_ptr<CycleObserver>> observers;
  RunResult result;
  try {
    // --video checks its file name first: a bad one must not cost an earlier run.
    if (!opt.video.empty()) observers.push_back(std::make_unique<VideoObserver>(loaded.config, opt.video));
    // The recording before --out: it may lie inside it, which then sees it empty.
    if (!opt.record.empty()) prepare_output_dir(opt.record, recording_layout(), opt.force);
    prepare_output_dir(ro.out_dir, run_layout(), opt.force);
    if (opt.snapshot) observers.push_back(std::make_unique<SnapshotObserver>(loaded.config, ro.out_dir));
    if (!opt.record.empty()) observers.push_back(std::make_unique<RecordObserver>(opt.record));
    if (opt.display) observers.push_back(std::make_unique<DisplayObserver>(loaded.config));
    for (auto& o : observers) ro.observers.push_back(o.get());
    result = run_pipeline(pipeline, loaded.config, ro);
  } catch (const OutputError& e) {  // config.toml: before anything started
    std::cerr << "error: " << e.what() << "; nothing was commanded\n";
    return kExitNotConverged;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kExitUsage;
  }
  if (!result.output_error.empty()) {
    // Never "converged" with a cut log or an empty summary: one error line,
    // what the run itself did after it, exit 1.
    std::cerr << "error: " << result.output_error << "; the run's outputs in " << ro.out_dir << " are incomplete\n";
    std::cerr << "the run: " << describe(result) << "\n";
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

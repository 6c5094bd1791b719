// `softservo identify CONFIG --out FILE`: the offline identification a
// component offers through softservo::Identifiable (the least-squares method
// of the paper's Section III-A-1, eqs. 5–8, is one).
//
// The host knows nothing of the method: it builds the pipeline as `run` does
// but with the [estimator] told it is being identified (Context::identifying,
// so the model file it will write need not exist), asks that estimator for
// the interface, and runs its own loop (same clock, safety layer, world,
// camera, tracker and features as `run`) for the duration the component asks
// for, while the component commands its testing deformations and records.
// A run that ends early (fault, safety stop) writes nothing and exits 1.
#include "cli/commands.hpp"
#include "cli/load.hpp"
#include "run/loop.hpp"
#include "util/messages.hpp"

#include "softservo/identifiable.hpp"

#include <fmt/format.h>

#include <iostream>

namespace softservo::host {

int identify_command(const CommonOptions& common, const std::string& config, const std::vector<std::string>& overrides,
                     const std::string& out_file) {
  LoadedPipeline loaded;
  Pipeline pipeline;
  Identifiable* identifiable = nullptr;
  try {
    loaded = load_pipeline(common, config, overrides);
    auto& cfg = loaded.config;
    pipeline = Pipeline::build(cfg, *loaded.registry, BuildPurpose::Identify);
    identifiable = dynamic_cast<Identifiable*>(pipeline.estimator.get());
    if (!identifiable) {
      print_error(cfg.estimator.where.str() + ": [estimator] \"" + cfg.estimator.plugin +
                  "\" cannot be identified offline (it does not implement softservo::Identifiable); "
                  "`identify` needs an estimator that does, such as least_squares");
      return kExitUsage;
    }
    const double duration = identifiable->begin_identification();
    if (!(duration > 0.0)) {
      print_error(
          fmt::format("[estimator] \"{}\" asked for an identification run of {:g} s", cfg.estimator.plugin, duration));
      return kExitUsage;
    }
    cfg.task.duration = duration;
  } catch (const std::exception& e) {
    print_error(e.what());
    return kExitUsage;
  }

  RunOptions ro;  // no run outputs: the product is FILE
  ro.quiet = true;
  RunResult result;
  try {
    result = run_pipeline(pipeline, loaded.config, ro);
  } catch (const std::exception& e) {
    print_error(e.what());
    return kExitUsage;
  }
  if (!result.stop.is(StopKind::Timeout)) {  // the testing motion ends by running its full duration
    print_error("testing deformations stopped early: " + result.stop.text());
    return kExitNotConverged;
  }
  try {
    std::cout << identifiable->finish_identification(out_file) << "\n";
  } catch (const std::exception& e) {
    print_error(e.what());
    return kExitNotConverged;
  }
  return kExitOk;
}

}  // namespace softservo::host

// `softservo identify CONFIG --out FILE`: the offline identification of the
// least-squares method (the paper's Section III-A-1, eqs. 5–8).
//
// It runs the pipeline's own loop (same clock, safety layer, world, camera,
// tracker and features as `run`), but with the [estimator] — which must be
// `least_squares` — replaced by an IdentificationRecorder: the loop stays in
// its exploration phase, commanding the testing deformations (a Lissajous
// motion of identify_amplitude around the start, for identify_duration
// seconds), while every fresh (x, η) pair is recorded. Then b̂ is fitted by
// fit_least_squares() (SVD, Tikhonov when W⃗ᵀW⃗ is singular) and written to
// FILE, which `least_squares` loads through its `file` key.
//
// The host declares it in commands.hpp, adds the subcommand in main.cpp and
// links softservo_framework to estimators_impl; the guard below keeps a tree
// without that link compiling (the file is then empty).
#if __has_include("estimators/identification_recorder.hpp")

#include "cli/commands.hpp"
#include "cli/load.hpp"
#include "estimators/identification_recorder.hpp"
#include "estimators/least_squares_estimator.hpp"
#include "estimators/least_squares_fit.hpp"
#include "estimators/parameter_file.hpp"
#include "run/loop.hpp"

#include <iostream>
#include <memory>

namespace softservo::host {

int identify_command(const CommonOptions& common, const std::string& config,
                     const std::vector<std::string>& overrides, const std::string& out_file) {
  LoadedPipeline loaded;
  Pipeline pipeline;
  estimators::IdentifySettings settings;
  try {
    loaded = load_pipeline(common, config, overrides);
    auto& cfg = loaded.config;
    if (cfg.estimator.plugin != "least_squares") {
      std::cerr << "error: " << config << ": identify needs [estimator] plugin = \"least_squares\" (it reads "
                << "degrees and identify_* from it), got \"" << cfg.estimator.plugin << "\"\n";
      return kExitUsage;
    }
    const Params declared = cfg.estimator.params;
    // b̂ does not exist yet: build the pipeline with zero inline parameters
    cfg.estimator.params = estimators::identification_build_params(declared);
    pipeline = Pipeline::build(cfg, *loaded.registry);
    settings = estimators::identify_settings(declared, pipeline.m);
    pipeline.estimator = std::make_shared<estimators::IdentificationRecorder>(settings, pipeline.m, cfg.task.period);
    cfg.task.duration = settings.duration_s;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kExitUsage;
  }
  auto* recorder = static_cast<estimators::IdentificationRecorder*>(pipeline.estimator.get());

  RunOptions ro;  // no run outputs: the product is FILE
  ro.quiet = true;
  RunResult result;
  try {
    result = run_pipeline(pipeline, loaded.config, ro);
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kExitUsage;
  }
  if (!result.stop.is(StopKind::Timeout)) {  // the testing motion ends by running its full duration
    std::cerr << "error: testing deformations stopped early: " << result.stop.text() << "\n";
    return kExitNotConverged;
  }
  try {
    const estimators::FitResult fit =
        estimators::fit_least_squares(settings.regressor, recorder->data(), settings.fit);
    estimators::write_parameter_file(out_file, settings.regressor, fit);
    std::cout << "identified " << fit.b.size() << " parameters from " << fit.samples << " samples ("
              << (fit.regularised ? "W'W singular: Tikhonov-regularised" : "full rank") << ", condition "
              << fit.condition << ", residual rms " << fit.residual_rms << ") -> " << out_file << "\n";
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kExitNotConverged;
  }
  return kExitOk;
}

}  // namespace softservo::host

#endif

// Runs a pipeline through libsoftservo-host as an embedding program would:
// load with an override, validate, run in memory, check the result and its
// record; then a bad override must be a PipelineError at "--set".
//
//   embed_softservo PIPELINE.toml OUT_DIR
#include <softservo/host.hpp>

#include <cmath>
#include <cstdio>

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: embed_softservo PIPELINE.toml OUT_DIR\n");
    return 2;
  }
  try {
    const softservo::Host host;
    const softservo::Pipeline pipeline = host.load(argv[1], {"task.seed=2"});
    const softservo::Validation v = pipeline.validate();
    softservo::RunSettings settings;
    settings.out_dir = argv[2];
    const softservo::RunResult r = pipeline.run(settings);
    const std::vector<double> t = r.record.column("t");
    std::printf("%s: %s after %.3f s, %ld cycles, m = %d, %zu columns, final error norm %.3g\n", r.task.c_str(),
                r.stop_message.c_str(), r.time_s, r.cycles, v.m, r.record.columns.size(), r.final_error_norm);
    if (r.stop != softservo::StopReason::Converged || !r.converged) return 1;
    if (r.record.rows() != static_cast<std::size_t>(r.cycles) || t.empty() || std::abs(t.back() - r.time_s) > 1e-9)
      return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  try {
    softservo::Host().load(argv[1], {"estimator.gian=0.1"});
  } catch (const softservo::PipelineError& e) {
    std::printf("bad override: %s (file '%s')\n", e.what(), e.file().c_str());
    return e.file().rfind("--set", 0) == 0 ? 0 : 1;
  }
  return 1;
}

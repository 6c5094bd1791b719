// `softservo validate CONFIG`: every check short of running.
#include "cli/commands.hpp"
#include "cli/load.hpp"
#include "run/pipeline.hpp"
#include "util/messages.hpp"

#include <iostream>

namespace softservo::host {

int validate_command(const CommonOptions& common, const std::string& config,
                     const std::vector<std::string>& overrides) {
  try {
    auto loaded = load_pipeline(common, config, overrides);
    auto pipeline = Pipeline::build(loaded.config, *loaded.registry);
    const int k = pipeline.tracker->point_count();
    if (k >= 0) pipeline.check_points(loaded.config, k);
    std::cout << config << ": ok (m = " << pipeline.m << ", n = " << pipeline.n << ", " << pipeline.features.size()
              << " feature block(s), " << pipeline.robots.size() << " robot(s)"
              << (k >= 0 ? ", k = " + std::to_string(k) + " points" : std::string(", k known after the first frame"))
              << ")\n";
    return kExitOk;
  } catch (const std::exception& e) {
    print_error(e.what());
    return kExitUsage;
  }
}

}  // namespace softservo::host

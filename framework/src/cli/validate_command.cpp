// `softservo validate CONFIG`: every check short of running, through the
// library (softservo/host.hpp) as any program would.
#include "cli/commands.hpp"
#include "softservo/host.hpp"
#include "util/messages.hpp"

#include <iostream>

namespace softservo::host {

int validate_command(const CommonOptions& common, const std::string& config,
                     const std::vector<std::string>& overrides) {
  try {
    const softservo::Host host(HostOptions{common.plugin_paths});
    const softservo::Pipeline pipeline = host.load(config, overrides);
    for (const auto& w : pipeline.warnings()) print_line(w);
    const Validation v = pipeline.validate();
    std::cout << config << ": ok (m = " << v.m << ", n = " << v.n << ", " << v.feature_blocks << " feature block(s), "
              << v.robots << " robot(s)"
              << (v.points ? ", k = " + std::to_string(*v.points) + " points"
                           : std::string(", k known after the first frame"))
              << ")\n";
    return kExitOk;
  } catch (const std::exception& e) {
    print_error(e.what());
    return kExitUsage;
  }
}

}  // namespace softservo::host

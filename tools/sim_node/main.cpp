// softservo-sim-node CONFIG [--set K=V]... [--ns NS] [--command-timeout S]
//                   [--plugin-path DIR]... [--track] [ROS remappings NAME:=VALUE]...
//
// The simulated world of a normal pipeline file (its [world], [camera] and
// [[robots]]) as a ROS 1 node, so a host in another process — or on another
// machine (ROS_MASTER_URI) — drives it through ros.camera and ros.velocity.
// The pipeline's tracker, features, estimator and controller are built (the
// file is validated as a whole) but not used. A file without a [world]
// serves its robots alone (e.g. `mock`: a peer for ros.velocity's tests).
#include "cli/commands.hpp"
#include "cli/load.hpp"
#include "util/messages.hpp"
#include "world_server.hpp"

#include <softservo/interrupt.hpp>

#include <csignal>
#include <cstdlib>
#include <cstring>

namespace {

std::atomic<bool> g_quit{false};
extern "C" void on_signal(int) {
  g_quit.store(true);
  softservo::request_stop();
}

int usage(const char* why) {
  softservo::host::print_error(
      std::string(why) +
      "\nusage: softservo-sim-node CONFIG [--set KEY=VALUE]... [--ns NS] [--command-timeout S] "
      "[--plugin-path DIR]... [--track] [NAME:=VALUE]...");
  return softservo::host::kExitUsage;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace softservo;
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  std::string config;
  std::vector<std::string> overrides;
  host::CommonOptions common;
  simnode::ServerOptions opt;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&](const char* name) -> const char* {
      if (i + 1 >= argc) return nullptr;
      (void)name;
      return argv[++i];
    };
    if (a == "--set" || a == "--ns" || a == "--command-timeout" || a == "--plugin-path") {
      const char* v = value(a.c_str());
      if (!v) return usage((a + " needs a value").c_str());
      if (a == "--set")
        overrides.push_back(v);
      else if (a == "--ns")
        opt.ns = v;
      else if (a == "--plugin-path")
        common.plugin_paths.push_back(v);
      else
        opt.command_timeout = std::atof(v);
    } else if (a == "--track") {
      opt.track = true;
    } else if (a.find(":=") != std::string::npos) {
      continue;  // a ROS remapping: ros::init reads it from argv
    } else if (a.rfind("--", 0) == 0) {
      return usage(("unknown option " + a).c_str());
    } else if (config.empty()) {
      config = a;
    } else {
      return usage("one CONFIG only");
    }
  }
  if (config.empty()) return usage("CONFIG is missing");
  if (!(opt.command_timeout > 0)) return usage("--command-timeout must be > 0");
  host::LoadedPipeline loaded;
  host::Pipeline pipeline;
  try {
    loaded = host::load_pipeline(common, config, overrides);
    pipeline = host::Pipeline::build(loaded.config, *loaded.registry);
  } catch (const std::exception& e) {
    host::print_error(e.what());
    return host::kExitUsage;
  }
  opt.period = loaded.config.task.period;
  for (const auto& r : loaded.config.robots) {
    // A ros.velocity robot's `axes` (validated as texts by its declaration).
    const Value* axes = r.params.find("axes");
    const auto* names = axes ? std::get_if<Strings>(axes) : nullptr;
    opt.axes.push_back(names ? *names : Strings{});
  }
  return simnode::serve(pipeline, opt, g_quit, argc, argv);
}

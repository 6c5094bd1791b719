#include "node_command.hpp"

#include "cli/commands.hpp"
#include "util/messages.hpp"

#include <softservo/interrupt.hpp>
#include <softservo/settings.hpp>

#include <optional>

#include <csignal>
#include <cstdlib>

namespace softservo::sim_node {

namespace {

std::atomic<bool> g_quit{false};
extern "C" void on_signal(int) {
  g_quit.store(true);
  softservo::request_stop();
}

// The one key of a robot the node reads: its `axes`, when it declares them.
struct RobotAxes {
  std::optional<Strings> axes;
  static const SettingsSpec<RobotAxes>& spec() {
    static const auto spec = [] {
      SettingsSpec<RobotAxes> s;
      s.field("axes", &RobotAxes::axes).doc("the robot's task axes, named in its JointState");
      return s;
    }();
    return spec;
  }
};

int usage(const char* program, const std::string& why) {
  host::print_error(why + "\nusage: " + program +
                    " CONFIG [--set KEY=VALUE]... [--ns NS] [--command-timeout S] [--plugin-path DIR]... [--track] "
                    "[NAME:=VALUE]...");
  return host::kExitUsage;
}

}  // namespace

const std::atomic<bool>& install_quit_handlers() {
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  return g_quit;
}

int load_node_command(int argc, char** argv, const char* program, NodeCommand& out) {
  std::string config;
  std::vector<std::string> overrides;
  host::CommonOptions common;
  ServerOptions& opt = out.options;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--set" || a == "--ns" || a == "--command-timeout" || a == "--plugin-path") {
      if (i + 1 >= argc) return usage(program, a + " needs a value");
      const char* v = argv[++i];
      if (a == "--set")
        overrides.emplace_back(v);
      else if (a == "--ns")
        opt.ns = v;
      else if (a == "--plugin-path")
        common.plugin_paths.emplace_back(v);
      else
        opt.command_timeout = std::atof(v);
    } else if (a == "--track") {
      opt.track = true;
    } else if (a.find(":=") != std::string::npos) {
      continue;  // a ROS remapping: the middleware reads it from argv
    } else if (a.rfind("--", 0) == 0) {
      return usage(program, "unknown option " + a);
    } else if (config.empty()) {
      config = a;
    } else {
      return usage(program, "one CONFIG only");
    }
  }
  if (config.empty()) return usage(program, "CONFIG is missing");
  if (!(opt.command_timeout > 0)) return usage(program, "--command-timeout must be > 0");
  try {
    out.loaded = host::load_pipeline(common, config, overrides);
    out.pipeline = host::Pipeline::build(out.loaded.config, *out.loaded.registry);
  } catch (const std::exception& e) {
    host::print_error(e.what());
    return host::kExitUsage;
  }
  opt.period = out.loaded.config.task.period;
  for (const auto& r : out.loaded.config.robots) opt.axes.push_back(r.params.as<RobotAxes>().axes.value_or(Strings{}));
  return -1;
}

}  // namespace softservo::sim_node

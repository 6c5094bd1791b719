// softservo — the host program. Parses the command line and dispatches.
#include "cli/commands.hpp"
#include "cli/stop_signals.hpp"
#include "scaffold/templates.hpp"
#include "softservo/version.hpp"
#include "util/checked_file.hpp"
#include "util/messages.hpp"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <optional>
#include <thread>
#include <vector>

namespace {

// CLI11 messages are one line, but an option's value is quoted in them as given.
std::string one_line(std::string s) {
  std::replace(s.begin(), s.end(), '\n', ' ');
  return s;
}

// "a, b or c".
std::string one_of(const std::vector<std::string>& words) {
  std::string out;
  for (std::size_t i = 0; i < words.size(); ++i)
    out += (i == 0 ? "" : i + 1 == words.size() ? " or " : ", ") + words[i];
  return out;
}

CLI::App* add_run_command(CLI::App& app, softservo::host::RunCommandOptions& o) {
  auto* cmd = app.add_subcommand("run", "run a pipeline until it converges, times out or faults");
  cmd->add_option("config", o.config, "pipeline file (TOML)")->required();
  cmd->add_option("--set", o.overrides, "override KEY=VALUE (TOML value, dotted key; repeatable)");
  cmd->add_option("--out", o.out_dir, "output directory (default runs/<task name>)");
  cmd->add_option("--clock", o.clock, "virtual (as fast as possible, deterministic) or wall (real time)")
      ->check(CLI::IsMember({"virtual", "wall"}));
  cmd->add_option("--video", o.video, "write the frames with tracked points, targets and errors to FILE");
  cmd->add_option("--record", o.record, "save every frame the pipeline saw into DIR (replay with `video`)");
  cmd->add_flag("--snapshot", o.snapshot, "write PNGs of the first and last frames into the output directory");
  cmd->add_flag("--display", o.display, "show the camera view in a window");
  cmd->add_flag("--pick", o.pick, "click the tracker's initial points on the first camera frame before the run");
  cmd->add_flag("--quiet", o.quiet, "print only the result line, warnings and errors");
  cmd->add_flag("--force", o.force, "replace an earlier run in --out (and an earlier recording in --record)");
  return cmd;
}

CLI::App* add_conformance_command(CLI::App& app, softservo::host::ConformanceCommandOptions& o) {
  auto* cmd = app.add_subcommand("conformance", "run the conformance checks on a plugin library");
  cmd->add_option("target", o.target, "library file or component name (not with --list)");
  // Checked as text first: a negative number would wrap round to 2^64 - 1.
  cmd->add_option("--seed", o.seed, "seed of every random draw of the checks")
      ->check(CLI::Validator(
          [](std::string& v) {
            const bool digits = !v.empty() && v.find_first_not_of("0123456789") == std::string::npos;
            errno = 0;
            if (digits) std::strtoull(v.c_str(), nullptr, 10);
            return digits && errno == 0 ? std::string()
                                        : "expected an integer from 0 to 18446744073709551615, got " + v;
          },
          "UINT"));
  cmd->add_option("--set", o.overrides,
                  "check with parameter KEY=VALUE instead of the drawn sets (TOML value; repeatable)");
  cmd->add_option("--points", o.points, "check features only at this many points")->check(CLI::Range(1, 1000));
  cmd->add_option("--known-failure", o.known_failures,
                  "COMPONENT:CHECK known to fail (tracked): reported as KNOWN, not counted (repeatable)");
  cmd->add_option("--peer", o.peer,
                  "robots: the driver's peer as one command line, started for each robot check ({dir}: its "
                  "directory, the driver's base_dir), e.g. \"softservo-robot-server --socket {dir}/robot.sock "
                  "--report\"");
  cmd->add_option(
      "--untested-ok", o.untested_ok,
      "COMPONENT expected to go untested (every check of its kind skipped): shown, not counted (repeatable)");
  cmd->add_flag("--list", o.list, "print every check and what it proves, then exit");
  return cmd;
}

// A file-size limit (`ulimit -f`) would kill the process at the write that
// crosses it, with no error line and outputs cut short; ignored, the write
// fails with EFBIG and is reported as any failed write is: "error: cannot
// write PATH: File too large", outputs complete, exit 1. (Inherited across
// exec: the sweep's cases and gnuplot behave alike.)
void ignore_file_size_signal() { std::signal(SIGXFSZ, SIG_IGN); }

// `sweep` and its `merge` subcommand, with what they are given.
// --jobs and --shard are kept as typed: the command parses them strictly
// (CLI11 would take "0x10" and " 1").
struct SweepCli {
  softservo::host::SweepCommandOptions options;
  std::string jobs, shard;
  CLI::Option *jobs_option = nullptr, *shard_option = nullptr;
  std::vector<std::string> merge_dirs;
  std::string merge_out;
  bool merge_force = false;
  CLI::App* cmd = nullptr;
  CLI::App* merge_cmd = nullptr;

  // The options with --jobs and --shard where given (even as "").
  softservo::host::SweepCommandOptions given() const {
    softservo::host::SweepCommandOptions o = options;
    if (jobs_option->count() > 0) o.jobs = jobs;
    if (shard_option->count() > 0) o.shard = shard;
    return o;
  }
};

void add_sweep_command(CLI::App& app, SweepCli& s) {
  s.options.default_jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  s.cmd = app.add_subcommand("sweep",
                             "run a study: a pipeline over a grid of overrides, each case "
                             "in its own process (docs/studies.md)");
  s.cmd->add_option("study", s.options.study, "study file (TOML)");
  s.cmd->add_option("--out", s.options.out_dir, "output directory: results.csv, summary.md, figures, cases/");
  s.jobs_option = s.cmd->add_option("--jobs,-j", s.jobs, "cases run at once (default: the number of cores)");
  s.shard_option = s.cmd->add_option("--shard", s.shard, "I/N: run only the I-th of N deterministic slices");
  s.cmd->add_flag("--dry-run", s.options.dry_run, "check every case and print its command; run nothing");
  s.cmd->add_flag("--force", s.options.force, "start afresh: replace an earlier study in --out instead of resuming it");
  s.merge_cmd = s.cmd->add_subcommand("merge", "join the results of shards of one study");
  s.merge_cmd->add_option("dirs", s.merge_dirs, "the shards' output directories")->required();
  s.merge_cmd->add_option("--out", s.merge_out, "output directory")->required();
  s.merge_cmd->add_flag("--force", s.merge_force, "replace an earlier merge in --out");
}

// `probe` and `find-target`, the plugin author's tools, with what they are given.
struct AuthorToolsCli {
  std::string probe_config;
  std::vector<std::string> probe_overrides;
  std::string target_config, target_velocity;
  double target_seconds = 0;
  std::vector<std::string> target_overrides;
  std::string target_out;
  CLI::App* probe_cmd = nullptr;
  CLI::App* target_cmd = nullptr;
};

void add_author_tools(CLI::App& app, AuthorToolsCli& t) {
  t.probe_cmd = app.add_subcommand("probe",
                                   "print a pipeline's first measurement: m, k, the tracked points s and each "
                                   "block's η beside its target (nothing is commanded)");
  t.probe_cmd->add_option("config", t.probe_config, "pipeline file (TOML)")->required();
  t.probe_cmd->add_option("--set", t.probe_overrides, "override KEY=VALUE (repeatable)");
  t.target_cmd = app.add_subcommand("find-target",
                                    "a reachable η*: hold a velocity V for T s on the simulated object "
                                    "(broyden's slow motion), print x(0), x(T) and η(T)");
  t.target_cmd->add_option("config", t.target_config, "pipeline file with [estimator] plugin = \"broyden\"")
      ->required();
  t.target_cmd->add_option("velocity", t.target_velocity, "V, one entry per x coordinate, e.g. \"[0.01, 0]\"")
      ->required();
  t.target_cmd->add_option("seconds", t.target_seconds, "T, s")->required()->check(CLI::PositiveNumber);
  t.target_cmd->add_option("--set", t.target_overrides, "override KEY=VALUE (repeatable)");
  t.target_cmd->add_option("--out", t.target_out,
                           "keep the probe run's outputs in this directory (log.csv, summary.json: s(T) too)");
}

// Parses the command line into the options app's commands were given; the
// code to exit with when it asked for help or the version, or was wrong.
std::optional<int> parse_command_line(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    // One line that starts with "error:", like every other error; CLI11's
    // own printer gives its bare message.
    softservo::host::print_error(one_line(e.what()) + "\nrun `softservo --help` for the commands and options");
    return softservo::host::kExitUsage;
  }
  return std::nullopt;
}

// `validate`, `plugins` and `inspect`: questions about pipelines and
// components, with what they are given.
struct QueriesCli {
  std::string validate_config;
  std::vector<std::string> validate_overrides;
  bool plugins_json = false, inspect_json = false;
  std::string inspect_name;
  CLI::App* validate_cmd = nullptr;
  CLI::App* plugins_cmd = nullptr;
  CLI::App* inspect_cmd = nullptr;
};

void add_queries(CLI::App& app, QueriesCli& q) {
  q.validate_cmd = app.add_subcommand("validate", "check a pipeline file without running it");
  q.validate_cmd->add_option("config", q.validate_config, "pipeline file (TOML)")->required();
  q.validate_cmd->add_option("--set", q.validate_overrides, "override KEY=VALUE (repeatable)");
  q.plugins_cmd = app.add_subcommand("plugins", "list every component: kind, name, version, description");
  q.plugins_cmd->add_flag("--json", q.plugins_json, "every component with its parameters, as JSON");
  q.inspect_cmd = app.add_subcommand("inspect", "describe one component and all its parameters");
  q.inspect_cmd->add_option("name", q.inspect_name, "component name (or task, safety, plugins, realtime, faults)")
      ->required();
  q.inspect_cmd->add_flag("--json", q.inspect_json, "the same, as JSON");
}

// `new-plugin`, with what it is given.
struct NewPluginCli {
  std::string kind, name, dir;
  CLI::App* cmd = nullptr;
};

void add_new_plugin_command(CLI::App& app, NewPluginCli& n) {
  n.cmd = app.add_subcommand("new-plugin", "write a ready-to-build plugin skeleton");
  const std::vector<std::string> scaffold_kinds = softservo::host::scaffold::kinds();
  n.cmd->add_option("kind", n.kind, one_of(scaffold_kinds))->required()->check(CLI::IsMember(scaffold_kinds));
  n.cmd->add_option("name", n.name, "component name, e.g. myfeat")->required();
  n.cmd->add_option("dir", n.dir, "directory to create")->required();
}

// `report`, with what it is given.
struct ReportCli {
  std::vector<std::string> runs;
  std::string out;
  bool force = false;
  CLI::App* cmd = nullptr;
};

void add_report_command(CLI::App& app, ReportCli& r) {
  r.cmd = app.add_subcommand("report", "PNG figures and a markdown summary of runs");
  r.cmd->add_option("runs", r.runs, "run directories")->required();
  r.cmd->add_option("--out", r.out, "output directory");
  r.cmd->add_flag("--force", r.force, "replace an earlier report in --out");
}

// `identify`, with what it is given.
struct IdentifyCli {
  std::string config, out;
  std::vector<std::string> overrides;
  CLI::App* cmd = nullptr;
};

void add_identify_command(CLI::App& app, IdentifyCli& i) {
  i.cmd = app.add_subcommand("identify",
                             "identify the model of a pipeline's [estimator] offline from "
                             "testing deformations (e.g. least_squares, eqs. 5-8)");
  i.cmd
      ->add_option("config", i.config,
                   "pipeline file whose [estimator] can be identified (e.g. plugin = \"least_squares\")")
      ->required();
  i.cmd->add_option("--out", i.out, "parameter file to write (the estimator's `file`)")->required();
  i.cmd->add_option("--set", i.overrides, "override KEY=VALUE (repeatable)");
}

// Every command with what it was given: the command line, parsed.
struct CommandLine {
  explicit CommandLine(CLI::App& app);
  CommandLine(const CommandLine&) = delete;  // app holds pointers into it
  CommandLine& operator=(const CommandLine&) = delete;

  softservo::host::CommonOptions common;
  std::string log_level;
  softservo::host::RunCommandOptions run;
  CLI::App* run_cmd = nullptr;
  SweepCli sweep;
  QueriesCli queries;
  AuthorToolsCli tools;
  softservo::host::ConformanceCommandOptions conformance;
  CLI::App* conformance_cmd = nullptr;
  NewPluginCli new_plugin;
  ReportCli report;
  IdentifyCli identify;
};

// Declares the global options and the commands, in the order --help lists them.
CommandLine::CommandLine(CLI::App& app) {
  app.set_version_flag("--version", std::string("softservo ") + SOFTSERVO_SDK_VERSION);
  app.require_subcommand(1);
  // Global options may also follow the subcommand: `softservo plugins --plugin-path DIR`.
  app.fallthrough();
  app.add_option("--plugin-path", common.plugin_paths, "extra plugin directory (searched first; repeatable)");
  app.add_option("--log-level", log_level,
                 "lowest level of message written on stderr: debug, info (default), warning or error "
                 "(also SOFTSERVO_LOG_LEVEL)")
      ->check(CLI::IsMember({"debug", "info", "warning", "error"}));
  run_cmd = add_run_command(app, run);
  add_sweep_command(app, sweep);
  add_queries(app, queries);
  add_author_tools(app, tools);
  conformance_cmd = add_conformance_command(app, conformance);
  add_new_plugin_command(app, new_plugin);
  add_report_command(app, report);
  add_identify_command(app, identify);
}

// Runs the one command the line names; its exit code.
int dispatch(const CommandLine& c) {
  using namespace softservo::host;
  if (*c.run_cmd) return run_command(c.common, c.run);
  if (*c.sweep.merge_cmd) return sweep_merge_command(c.sweep.merge_dirs, c.sweep.merge_out, c.sweep.merge_force);
  if (*c.sweep.cmd) {
    if (c.sweep.options.study.empty() || c.sweep.options.out_dir.empty()) {
      print_error("sweep needs a study file and --out DIR: softservo sweep STUDY.toml --out DIR");
      return kExitUsage;
    }
    return sweep_command(c.common, c.sweep.given());
  }
  const QueriesCli& q = c.queries;
  if (*q.validate_cmd) return validate_command(c.common, q.validate_config, q.validate_overrides);
  if (*q.plugins_cmd) return plugins_command(c.common, q.plugins_json);
  if (*q.inspect_cmd) return inspect_command(c.common, q.inspect_name, q.inspect_json);
  const AuthorToolsCli& t = c.tools;
  if (*t.probe_cmd) return probe_command(c.common, t.probe_config, t.probe_overrides);
  if (*t.target_cmd)
    return find_target_command(c.common, t.target_config, t.target_velocity, t.target_seconds, t.target_overrides,
                               t.target_out);
  if (*c.report.cmd) return report_command(c.report.runs, c.report.out, c.report.force);
  if (*c.identify.cmd) return identify_command(c.common, c.identify.config, c.identify.overrides, c.identify.out);
  if (*c.conformance_cmd) return conformance_command(c.common, c.conformance);
  if (*c.new_plugin.cmd) return new_plugin_command(c.new_plugin.kind, c.new_plugin.name, c.new_plugin.dir);
  return kExitUsage;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace softservo::host;
  // First of all (cli/stop_signals.hpp); the commands that never poll for
  // it get the default action back below.
  install_stop_signal_handlers();
  ignore_file_size_signal();
  CLI::App app{"softservo: model-free visually servoed deformation control of elastic objects"};
  CommandLine line(app);  // CLI11 writes into it as it parses
  if (const std::optional<int> exit_code = parse_command_line(app, argc, argv)) return *exit_code;

  apply_log_options(line.log_level, *line.run_cmd && line.run.quiet);

  // run, sweep and identify poll the flag (a driver connecting too); the
  // others end at once on Ctrl-C, as they always did.
  if (!*line.run_cmd && !*line.sweep.cmd && !*line.identify.cmd) restore_default_stop_signals();
  try {
    return dispatch(line);
  } catch (const OutputError& e) {
    print_error(e.what());  // cannot write PATH: reason
    return kExitNotConverged;
  } catch (const std::exception& e) {
    print_error(e.what());
    return kExitUsage;
  }
}

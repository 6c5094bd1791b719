// softservo/host.hpp — the softservo host as a library (libsoftservo-host):
// load a pipeline file, check it, run it into a directory or in memory, read
// the result; list and describe the components the plugin path offers; read
// a finished run or study back. The `softservo` program is one user of this
// API (run, validate, plugins, inspect); the Python package is another.
//
//   softservo::Host host;                        // the plugin search path
//   softservo::Pipeline p = host.load("configs/sim_points.toml", {"task.seed=3"});
//   softservo::RunResult r = p.run({});          // in memory: r.record holds every cycle
//   if (r.stop == softservo::StopReason::Converged) ...
//
// Errors: a pipeline file, an override or a parameter that is wrong throws
// PipelineError (file, line, column and message — what() is
// "file:line:col: message", the line `softservo validate` prints); a plugin
// that cannot be loaded throws PluginError; anything else Error
// (softservo/error.hpp).
//
// Compatibility (docs/architecture.md §9): SOFTSERVO_HOST_ABI is the
// library's SONAME number (libsoftservo-host.so.1); it changes when a
// declaration here changes layout or meaning. SOFTSERVO_HOST_API_MINOR
// counts additions that keep every earlier program working (new functions,
// new classes). The host's other exported symbols are its own, not API.
#pragma once

#include "softservo/error.hpp"

#include <atomic>
#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#define SOFTSERVO_HOST_ABI 1
#define SOFTSERVO_HOST_API_MINOR 0

namespace softservo {

// A pipeline file, an override or a parameter value that is wrong, with the
// place it is written at. file is the pipeline file, or "--set KEY=VALUE"
// for an override; line and column are 1-based (0 when the error is about
// the file as a whole).
class PipelineError : public Error {
 public:
  PipelineError(std::string file, int line, int column, std::string message);
  const std::string& file() const { return file_; }
  int line() const { return line_; }
  int column() const { return column_; }
  // The message without its "file:line:col: " prefix.
  const std::string& message() const { return message_; }

 private:
  std::string file_;
  int line_, column_;
  std::string message_;
};

// Why a run ended (summary.json's stop_reason, as a value to branch on).
enum class StopReason { Converged, Timeout, Interrupted, Fault };
// "converged", "timeout", "interrupted", "fault".
const char* to_string(StopReason r);

enum class RunClock { Virtual, Wall };

// One column of a run's per-cycle record (docs/architecture.md §6).
struct RecordColumn {
  std::string name;                 // as in log.csv's header: "t", "err0", "A01", "world.contact"
  std::string group;                // its group: "t", "err", "A", ..., "extra"
  int i = -1, j = -1;               // its entry in the group (Â: row, column); -1 where none
  std::optional<std::string> unit;  // "s", "px", "m/s", "" dimensionless; none: unknown
  std::string meaning;
};

// Every cycle of a run: one row per cycle, one value per column, row-major.
struct Record {
  std::vector<RecordColumn> columns;
  std::vector<double> values;  // rows() × columns.size()
  std::size_t rows() const { return columns.empty() ? 0 : values.size() / columns.size(); }
  // The index of the column of that name, or -1.
  int find(const std::string& name) const;
  // One column's values, a copy (throws Error naming an absent column).
  std::vector<double> column(const std::string& name) const;
};

struct RunResult {
  std::string task;
  bool converged = false;
  StopReason stop = StopReason::Timeout;
  std::string stop_message;  // summary.json's stop_reason: "converged", "fault: <which>, <values>", ...
  double time_s = 0.0;       // loop time at the stop
  std::optional<double> converge_time_s;
  double init_time_s = 0.0;
  double wall_time_s = 0.0;
  long cycles = 0;
  std::vector<double> final_error;  // Δη at the stop
  double final_error_norm = 0.0;
  std::string summary_json;  // the whole of summary.json (every field of §6), also for in-memory runs
  std::string config_toml;   // the resolved pipeline (config.toml)
  Record record;             // every cycle (when RunSettings::record)
  std::string out_dir;       // where the outputs are; empty for an in-memory run
  // The first output that could not be written completely ("cannot write
  // PATH: why"); the run itself is as above. Empty when all were written.
  std::string output_error;
};

struct RunSettings {
  std::string out_dir;  // config.toml, log.csv, summary.json go there; empty: no files
  bool force = false;   // replace an earlier run in out_dir (docs/architecture.md §5), never other files
  RunClock clock = RunClock::Virtual;
  bool record = true;  // keep every cycle in RunResult::record (as log.csv holds it, at full precision)
  bool quiet = true;   // no notes and warnings on stderr
  // Set (from any thread, a signal handler included) to end the run as
  // "interrupted": the robots are brought to rest and the outputs completed.
  const std::atomic<bool>* stop = nullptr;
};

// What validate() found: the sizes the pipeline agreed on.
struct Validation {
  int m = 0;                  // task coordinates (feature values)
  int n = 0;                  // robot coordinates (the robots' DOFs summed), n ≤ m
  int feature_blocks = 0;     // [[features]] tables
  int robots = 0;             // [[robots]] tables
  std::optional<int> points;  // k, when the tracker knows it before the first frame
};

class Host;

// A pipeline file loaded and resolved against the plugins: every key
// checked, defaults filled in. Built into components by validate() and run().
class Pipeline {
 public:
  Pipeline(Pipeline&&) noexcept;
  Pipeline& operator=(Pipeline&&) noexcept;
  ~Pipeline();

  const std::string& path() const;
  const std::string& task_name() const;
  const std::string& resolved_toml() const;  // what config.toml of a run holds
  // Deprecated key names and similar, one line each ("warning: ...").
  const std::vector<std::string>& warnings() const;

  // Builds every component and checks the dimensions agree; runs nothing.
  Validation validate() const;
  // Builds the components, runs to the stop and returns the result. Throws
  // before the first command only (a camera that cannot open, an output
  // directory holding other files); once a cycle has run, every failure is
  // a fault stop with the robots at rest. Each call is a fresh run.
  RunResult run(const RunSettings& settings) const;

 private:
  friend class Host;
  struct Impl;
  explicit Pipeline(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

// One parameter as a component (or a host table) declares it.
struct ParameterDescription {
  std::string name;
  std::string type;                  // "float", "int", "bool", "string", "float[]", ...
  int size = -1;                     // an array's fixed size; -1: any
  bool scalar_ok = false;            // an array that also takes one number for all
  std::string presence;              // "default", "required", "optional"
  std::optional<std::string> value;  // the default as TOML text
  std::string range;                 // "[0, 1]", "one of a, b", "any"
  std::string unit;                  // "" when none
  std::string doc;
};

struct ComponentDescription {
  std::string kind;  // "camera", "tracker", ..., "observer"; "table" for a host table
  std::string name;
  std::string version;
  std::string description;
  std::string library;       // the library's own name ("softservo_features"); empty for a host table
  std::string library_path;  // the file it was loaded from
  std::string sdk_version, compiler;
  int abi_major = 0, api_minor = 0;
  std::vector<std::string> traits;
  std::vector<ParameterDescription> parameters;
  std::vector<ParameterDescription> host_keys;  // keys the host reads in every table of this kind (points, target)
};

struct HostOptions {
  std::vector<std::string> plugin_paths;  // searched first, as `--plugin-path DIR`
};

// The plugin search path (docs/architecture.md §3) and what it offers.
class Host {
 public:
  explicit Host(HostOptions options = {});
  Host(Host&&) noexcept;
  Host& operator=(Host&&) noexcept;
  ~Host();

  // Parses the file, applies each "KEY=VALUE" override in order, loads the
  // libraries it names and resolves every table. Throws PipelineError or
  // PluginError.
  Pipeline load(const std::string& path, const std::vector<std::string>& overrides = {}) const;

  // Every component of every library on the path (loads them all), in
  // search order; libraries that were skipped are in warnings().
  std::vector<ComponentDescription> plugins() const;
  // One component, or a host table ("task", "safety", "filter", "realtime",
  // "faults", "plugins"). Throws PluginError with a suggestion for an
  // unknown name.
  ComponentDescription inspect(const std::string& name) const;
  // "skipped PATH: reason", one per library that failed to load.
  std::vector<std::string> warnings() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The JSON of `softservo plugins --json` and `softservo inspect NAME --json`
// (and of the Python package's plugins() and inspect()).
std::string to_json(const ComponentDescription& c);
std::string to_json(const std::vector<ComponentDescription>& components);

// A finished run read back from its directory: summary.json, config.toml
// and log.csv (the columns with their units, recognised from the header).
// Throws Error naming the file and line of anything malformed.
struct StoredRun {
  std::string dir;
  std::string summary_json;
  std::string config_toml;
  Record record;
};
StoredRun read_run(const std::string& dir);

// A column of a table read back (a study's results.csv): numbers (an empty
// field is NaN), booleans (every field "true" or "false"; as 1 and 0 in
// numbers) or text (any other column).
struct TableColumn {
  enum class Type { Number, Bool, Text };
  std::string name;
  Type type = Type::Number;
  std::vector<double> numbers;     // Number, Bool
  std::vector<std::string> texts;  // Text
};
// A study's results.csv (docs/studies.md), one entry per column.
std::vector<TableColumn> read_study_results(const std::string& study_dir);

// The `softservo` program installed with this library (<libdir>/../bin/softservo).
std::string program_path();
// SOFTSERVO_SDK_VERSION of the library.
const char* version();

}  // namespace softservo

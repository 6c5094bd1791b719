// The observer options of `softservo run`: each stands for one [[observers]]
// table of the media library (plugins/media), appended after the pipeline
// file's own, so the resolved config.toml shows it and running that file
// again repeats the run:
//
//   --video FILE   [[observers]] plugin = "media.video"     path = "FILE" (absolute)
//   --snapshot     [[observers]] plugin = "media.snapshot"  (first.png, last.png in the run's directory)
//   --record DIR   [[observers]] plugin = "media.record"    dir = "DIR" (absolute)
//   --display      [[observers]] plugin = "media.display"
//
// A path given on the command line is made absolute here: it means what
// the user typed, relative to the current directory, wherever the run's
// output directory is.
#pragma once

#include "cli/commands.hpp"
#include "config/document.hpp"
#include "config/pipeline_config.hpp"

#include <string>
#include <vector>

namespace softservo::host {

// The name of the component --pick shows its window with (a
// softservo::PickWindow), and of the ones the options above append.
inline constexpr const char* kPickWindowComponent = "media.display";

// Appends the tables the options ask for to `doc`. Throws Error for
// --display without a graphical session, before anything is loaded.
void append_observer_options(ConfigDocument& doc, const RunCommandOptions& opt);

// Makes ready the directories the media observers of `cfg` write into,
// whether an option or the file asked for them: a recording directory
// (media.record) follows the rule of an earlier output (util/output_dir.hpp:
// refused, or with --force replaced), and the directory of a video file is
// created. Throws Error naming the directory.
void prepare_observer_outputs(const PipelineConfig& cfg, const std::string& out_dir, bool force);

// The files the run's observers add to its output directory, for the
// "outputs:" line (first.png and last.png of a media.snapshot there, ...).
std::vector<std::string> observer_files_in(const PipelineConfig& cfg, const std::string& out_dir);

}  // namespace softservo::host
